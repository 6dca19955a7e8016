#include "IoTestSupport.h"

#include "trav/io/MapServerIO.h"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <filesystem>

namespace trav::io
{
    namespace
    {
        using test::expectInputError;
        using test::mapYaml;
        using test::TempDir;
        using test::writePgm;
        using test::writeText;

        /// Expected values given like the image: top row first.
        void expectValues(const OccupancyGrid &grid, const std::vector<std::vector<int>> &rows_top_first)
        {
            const int height = static_cast<int>(rows_top_first.size());
            ASSERT_EQ(grid.geometry.sizeY(), height);
            ASSERT_EQ(grid.geometry.sizeX(), static_cast<int>(rows_top_first.front().size()));
            for (int row = 0; row < height; ++row)
                for (int x = 0; x < grid.geometry.sizeX(); ++x)
                    EXPECT_EQ(int(grid.values(x, height - 1 - row)), rows_top_first[row][x])
                        << "image row " << row << ", column " << x;
        }

        /// An RGBA image from grey values and alphas, top row first.
        cv::Mat greyAlphaImage(const std::vector<std::vector<std::pair<int, int>>> &rows)
        {
            cv::Mat image(static_cast<int>(rows.size()), static_cast<int>(rows.front().size()), CV_8UC4);
            for (int r = 0; r < image.rows; ++r)
                for (int c = 0; c < image.cols; ++c)
                {
                    const auto [grey, alpha] = rows[r][c];
                    image.at<cv::Vec4b>(r, c) = cv::Vec4b(grey, grey, grey, alpha);
                }
            return image;
        }

        // Top row: 255, 0, 205; bottom row: 89, 254, 90. occ = 1 - v/255:
        // 255 -> 0.0, 0 -> 1.0, 205 -> 0.19608, 89 -> 0.65098, 254 -> 0.00392, 90 -> 0.64706.
        const std::vector<std::vector<int>> kTrinaryPixels = {{255, 0, 205}, {89, 254, 90}};
    }  // namespace

    TEST(MapServerYaml, ReadsEveryKeyAndResolvesTheImageAgainstTheYamlFolder)
    {
        TempDir dir;
        std::filesystem::create_directory(dir.file("maps"));
        writeText(dir.file("maps/m.yaml"), mapYaml({{"image", "img/m.pgm"}, {"mode", "Scale"}, {"negate", "1"}}));
        const MapServerMetadata m = loadMapServerYaml(dir.file("maps/m.yaml"));
        EXPECT_EQ(m.image, dir.file("maps") + "/img/m.pgm");
        EXPECT_EQ(m.resolution, 0.5);
        EXPECT_EQ(m.origin, Eigen::Vector2d(1.0, -2.0));
        EXPECT_EQ(m.origin_yaw, 0.0);
        EXPECT_TRUE(m.negate);
        EXPECT_EQ(m.occupied_thresh, 0.65);
        EXPECT_EQ(m.free_thresh, 0.196);
        EXPECT_EQ(m.mode, MapMode::Scale);  // case-insensitive, like nav2
        EXPECT_EQ(m.yaml_path, dir.file("maps/m.yaml"));
    }

    TEST(MapServerYaml, DefaultsAndAlternativeSpellings)
    {
        TempDir dir;
        writeText(dir.file("a.yaml"), mapYaml({{"image", "/abs/map.pgm"}, {"negate", "true"}}));
        const MapServerMetadata a = loadMapServerYaml(dir.file("a.yaml"));
        EXPECT_EQ(a.mode, MapMode::Trinary);  // mode is optional
        EXPECT_TRUE(a.negate);                // a boolean works too
        EXPECT_EQ(a.image, "/abs/map.pgm");   // absolute paths stay
        writeText(dir.file("b.yaml"), mapYaml({{"negate", "false"}, {"mode", "raw"}, {"extra_key", "ignored"}}));
        const MapServerMetadata b = loadMapServerYaml(dir.file("b.yaml"));
        EXPECT_FALSE(b.negate);
        EXPECT_EQ(b.mode, MapMode::Raw);
        writeText(dir.file("c.yaml"), mapYaml({{"negate", "2"}}));
        EXPECT_TRUE(loadMapServerYaml(dir.file("c.yaml")).negate);  // nav2: any non-zero integer
    }

    TEST(MapServerYaml, EveryMissingRequiredKeyIsNamed)
    {
        TempDir dir;
        for (const std::string key : {"image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh"})
        {
            const std::string path = dir.file("missing_" + key + ".yaml");
            writeText(path, mapYaml({{key, std::nullopt}}));
            SCOPED_TRACE(key);
            expectInputError([&] { loadMapServerYaml(path); }, {path, "'" + key + "'", "missing"});
        }
    }

    TEST(MapServerYaml, WrongTypesAreNamed)
    {
        TempDir dir;
        const std::vector<std::tuple<std::string, std::string, std::string>> cases = {
            {"image", "[a, b]", "wrong type"},      {"resolution", "abc", "wrong type"},
            {"resolution", "[0.5]", "wrong type"},  {"origin", "1.0", "wrong type"},
            {"origin", "[1.0, 2.0]", "3 numbers"},  {"origin", "[1.0, x, 0.0]", "not a number"},
            {"origin", "{x: 1}", "wrong type"},     {"negate", "maybe", "wrong type"},
            {"negate", "0.5", "wrong type"},        {"occupied_thresh", "high", "wrong type"},
            {"free_thresh", "[0.1]", "wrong type"}, {"mode", "[trinary]", "wrong type"},
        };
        int i = 0;
        for (const auto &[key, value, why] : cases)
        {
            const std::string path = dir.file("type_" + std::to_string(i++) + ".yaml");
            writeText(path, mapYaml({{key, value}}));
            SCOPED_TRACE(key + ": " + value);
            expectInputError([&] { loadMapServerYaml(path); }, {path, "'" + key + "'", why});
        }
    }

    TEST(MapServerYaml, BadValuesAreNamed)
    {
        TempDir dir;
        const std::vector<std::tuple<std::string, std::string, std::string>> cases = {
            {"resolution", "0", "> 0"},
            {"resolution", "-0.1", "> 0"},
            {"resolution", ".nan", "finite"},
            {"resolution", ".inf", "finite"},
            {"origin", "[.nan, 0.0, 0.0]", "finite"},
            {"origin", "[0.0, -.inf, 0.0]", "finite"},
            {"origin", "[0.0, 0.0, 0.1]", "rotated maps are not supported"},
            {"occupied_thresh", ".nan", "finite"},
            {"occupied_thresh", "1.5", "[0, 1]"},
            {"free_thresh", "-0.1", "[0, 1]"},
            {"free_thresh", "0.7", "smaller than occupied_thresh"},
            {"free_thresh", "0.65", "smaller than occupied_thresh"},
            {"mode", "ternary", "unknown mode 'ternary'"},
            {"image", "\"\"", "empty"},
            {"mode", "", "no value"},
            {"resolution", "", "missing"},
        };
        int i = 0;
        for (const auto &[key, value, why] : cases)
        {
            const std::string path = dir.file("value_" + std::to_string(i++) + ".yaml");
            writeText(path, mapYaml({{key, value}}));
            SCOPED_TRACE(key + ": " + value);
            expectInputError([&] { loadMapServerYaml(path); }, {path, "'" + key + "'", why});
        }
    }

    TEST(MapServerYaml, UnreadableOrMalformedFiles)
    {
        TempDir dir;
        expectInputError([&] { loadMapServerYaml(dir.file("none.yaml")); }, {"none.yaml", "does not exist"});
        writeText(dir.file("syntax.yaml"), "image: [unclosed\nresolution: 0.5\n");
        expectInputError([&] { loadMapServerYaml(dir.file("syntax.yaml")); }, {"syntax.yaml", "syntax error", "line"});
        writeText(dir.file("list.yaml"), "- a\n- b\n");
        expectInputError([&] { loadMapServerYaml(dir.file("list.yaml")); }, {"list.yaml", "mapping"});
    }

    TEST(MapServerOccupancy, TrinaryAsNav2WithRowFlipAndGeometry)
    {
        TempDir dir;
        writePgm(dir.file("map.pgm"), kTrinaryPixels);
        writeText(dir.file("map.yaml"), mapYaml());
        const OccupancyGrid grid = loadMapServerOccupancy(dir.file("map.yaml"));
        EXPECT_EQ(grid.geometry, GridGeometry(0.5, {1.0, -2.0}, 3, 2));
        // Image row 0 (top) is y = 1.
        expectValues(grid, {{0, 100, -1}, {100, 0, -1}});
        EXPECT_EQ(grid.values(0, 1), 0);    // top-left pixel 255 (white)
        EXPECT_EQ(grid.values(0, 0), 100);  // bottom-left pixel 89
        EXPECT_EQ(grid.values(2, 0), -1);   // bottom-right pixel 90
    }

    TEST(MapServerOccupancy, TrinaryNegated)
    {
        TempDir dir;
        writePgm(dir.file("map.pgm"), kTrinaryPixels);
        writeText(dir.file("map.yaml"), mapYaml({{"negate", "1"}}));
        // occ = shade: 255 -> 1, 0 -> 0, 205 -> 0.804, 89 -> 0.349, 254 -> 0.996, 90 -> 0.353.
        expectValues(loadMapServerOccupancy(dir.file("map.yaml")), {{100, 0, 100}, {-1, 100, -1}});
    }

    TEST(MapServerOccupancy, ScaleAsNav2WithAlphaUnknown)
    {
        TempDir dir;
        cv::imwrite(dir.file("map.png"), greyAlphaImage({{{128, 255}, {180, 255}, {255, 0}},
                                                         {{0, 255}, {255, 255}, {128, 254}},
                                                         {{100, 255}, {64, 255}, {200, 255}}}));
        writeText(dir.file("map.yaml"), mapYaml({{"image", "map.png"}, {"mode", "scale"}, {"free_thresh", "0.25"}}));
        // occ = 1 - v/255; value = rint((occ - 0.25) / 0.4 * 100):
        // 128: 62.01 -> 62; 180: 11.03 -> 11; 100: 89.46 -> 89; 64: occ 0.749 > 0.65 -> 100;
        // 200: occ 0.2157 < 0.25 -> 0; 0 -> 100; 255 -> 0; alpha < 255 -> -1.
        expectValues(loadMapServerOccupancy(dir.file("map.yaml")), {{62, 11, -1}, {100, 0, -1}, {89, 100, 0}});
    }

    TEST(MapServerOccupancy, TrinaryAveragesAlphaIn)
    {
        TempDir dir;
        cv::imwrite(dir.file("map.png"), greyAlphaImage({{{255, 0}, {255, 128}, {255, 255}, {0, 0}}}));
        writeText(dir.file("map.yaml"), mapYaml({{"image", "map.png"}}));
        // shade = (3 v + alpha) / (4 * 255): 0.75 -> occ 0.25 -> -1; 0.8755 -> occ 0.1245 -> 0; 1 -> 0;
        // 0 -> occ 1 -> 100.
        expectValues(loadMapServerOccupancy(dir.file("map.yaml")), {{-1, 0, 0, 100}});
    }

    TEST(MapServerOccupancy, ColourUsesTheChannelMean)
    {
        TempDir dir;
        cv::Mat image(1, 3, CV_8UC3);
        image.at<cv::Vec3b>(0, 0) = cv::Vec3b(0, 0, 255);      // red: shade 1/3, occ 0.667 -> 100
        image.at<cv::Vec3b>(0, 1) = cv::Vec3b(255, 255, 0);    // cyan: shade 2/3, occ 0.333 -> -1
        image.at<cv::Vec3b>(0, 2) = cv::Vec3b(255, 250, 255);  // near white: occ 0.0065 -> 0
        cv::imwrite(dir.file("map.png"), image);
        writeText(dir.file("map.yaml"), mapYaml({{"image", "map.png"}}));
        expectValues(loadMapServerOccupancy(dir.file("map.yaml")), {{100, -1, 0}});
    }

    TEST(MapServerOccupancy, RawModeKeepsValuesZeroToHundred)
    {
        TempDir dir;
        writePgm(dir.file("map.pgm"), {{0, 50, 100}, {101, 255, 128}});
        writeText(dir.file("map.yaml"), mapYaml({{"mode", "raw"}, {"negate", "1"}}));  // negate unused in raw
        expectValues(loadMapServerOccupancy(dir.file("map.yaml")), {{0, 50, 100}, {-1, -1, -1}});
        cv::Mat colour(1, 1, CV_8UC3, cv::Scalar(30, 60, 90));  // mean 60
        cv::imwrite(dir.file("colour.png"), colour);
        writeText(dir.file("colour.yaml"), mapYaml({{"mode", "raw"}, {"image", "colour.png"}}));
        expectValues(loadMapServerOccupancy(dir.file("colour.yaml")), {{60}});
    }

    TEST(MapServerOccupancy, SixteenBitImagesUseTheirFullRange)
    {
        TempDir dir;
        cv::Mat image(1, 3, CV_16UC1);
        image.at<std::uint16_t>(0, 0) = 0;
        image.at<std::uint16_t>(0, 1) = 32768;  // occ 0.49999 -> unknown
        image.at<std::uint16_t>(0, 2) = 65535;
        ASSERT_TRUE(cv::imwrite(dir.file("map.pgm"), image));
        writeText(dir.file("map.yaml"), mapYaml());
        expectValues(loadMapServerOccupancy(dir.file("map.yaml")), {{100, -1, 0}});
    }

    TEST(MapServerOccupancy, OccupancyFromShadeMatchesNav2AtThresholds)
    {
        MapServerMetadata m;  // thresholds exactly representable, so that occ hits them exactly
        m.occupied_thresh = 0.75;
        m.free_thresh = 0.25;
        EXPECT_EQ(occupancyFromShade(0.25, true, m), -1);  // occ 0.75 is not > 0.75
        EXPECT_EQ(occupancyFromShade(0.75, true, m), -1);  // occ 0.25 is not < 0.25
        EXPECT_EQ(occupancyFromShade(0.125, true, m), 100);
        EXPECT_EQ(occupancyFromShade(0.875, true, m), 0);
        m.mode = MapMode::Scale;
        EXPECT_EQ(occupancyFromShade(0.75, true, m), 0);    // rint(0) at the free threshold
        EXPECT_EQ(occupancyFromShade(0.25, true, m), 100);  // rint(100) at the occupied threshold
        EXPECT_EQ(occupancyFromShade(0.5, true, m), 50);    // occ 0.5 -> 50
        EXPECT_EQ(occupancyFromShade(0.5, false, m), -1);   // not opaque
        m.negate = true;
        EXPECT_EQ(occupancyFromShade(0.25, true, m), 0);  // occ = shade
        m.mode = MapMode::Raw;
        EXPECT_EQ(occupancyFromShade(100.0 / 255.0, true, m), 100);
        EXPECT_EQ(occupancyFromShade(101.0 / 255.0, true, m), -1);
    }

    TEST(MapServerOccupancy, ImageProblemsNameTheImageAndTheYaml)
    {
        TempDir dir;
        const std::string yaml = dir.file("map.yaml");
        writeText(yaml, mapYaml({{"image", "absent.pgm"}}));
        expectInputError([&] { loadMapServerOccupancy(yaml); }, {"absent.pgm", yaml, "'image'", "does not exist"});
        writeText(dir.file("corrupt.png"), "this is not a PNG file");
        writeText(yaml, mapYaml({{"image", "corrupt.png"}}));
        expectInputError([&] { loadMapServerOccupancy(yaml); }, {"corrupt.png", yaml, "not a PNG"});
        std::filesystem::create_directory(dir.file("folder.pgm"));
        writeText(yaml, mapYaml({{"image", "folder.pgm"}}));
        expectInputError([&] { loadMapServerOccupancy(yaml); }, {"folder.pgm", "not a regular file"});
        writeText(dir.file("odd.pgm"), std::string("P5\n1 1\n100\n") + char(100));
        writeText(yaml, mapYaml({{"image", "odd.pgm"}}));
        expectInputError([&] { loadMapServerOccupancy(yaml); }, {"odd.pgm", "maxval 100"});
    }

    TEST(MapServerMap, OccupancyBecomesTraversability)
    {
        TempDir dir;
        cv::imwrite(dir.file("map.png"),
                    greyAlphaImage({{{128, 255}, {0, 255}, {255, 0}}, {{255, 255}, {180, 255}, {100, 255}}}));
        writeText(dir.file("map.yaml"), mapYaml({{"image", "map.png"}, {"mode", "scale"}, {"free_thresh", "0.25"}}));
        const TraversabilityMap map = loadMapServerMap(dir.file("map.yaml"));
        // Occupancy (top row first): {62, 100, -1}, {0, 11, 89}.
        EXPECT_FLOAT_EQ(map.probability({0, 1}), 0.38F);
        EXPECT_FALSE(map.lethal({0, 1}));
        EXPECT_TRUE(map.lethal({1, 1}));
        EXPECT_EQ(map.probability({1, 1}), 0.0F);
        EXPECT_FALSE(map.observed({2, 1}));
        EXPECT_EQ(map.probability({0, 0}), 1.0F);
        EXPECT_FLOAT_EQ(map.probability({1, 0}), 0.89F);
        EXPECT_FLOAT_EQ(map.probability({2, 0}), 0.11F);
        EXPECT_EQ(map.observedCount(), 5U);

        MapServerImport import;
        import.lethal_threshold = 60;
        import.track_unknown = false;
        const TraversabilityMap strict = loadMapServerMap(dir.file("map.yaml"), import);
        EXPECT_TRUE(strict.lethal({0, 1}));    // 62 >= 60
        EXPECT_TRUE(strict.lethal({2, 0}));    // 89 >= 60
        EXPECT_TRUE(strict.observed({2, 1}));  // unknown -> free
        EXPECT_EQ(strict.probability({2, 1}), 1.0F);

        import.lethal_threshold = 0;
        expectInputError([&] { loadMapServerMap(dir.file("map.yaml"), import); }, {"lethal_threshold"});
    }

    namespace
    {
        TraversabilityMap sampleMap()
        {
            TraversabilityMap map(GridGeometry(0.25, {-1.5, 3.0}, 4, 3));
            map.setObserved({0, 0}, 1.0F);
            map.setObserved({1, 0}, 0.0F, true);
            map.setObserved({2, 0}, 0.37F);
            map.setObserved({3, 0}, 0.0F);  // observed, p = 0, not lethal
            map.setObserved({0, 1}, 0.5F);
            map.setObserved({1, 2}, 0.994F);
            map.setObserved({3, 2}, 0.2F, true);
            return map;
        }
    }  // namespace

    TEST(MapServerSave, TrinaryRoundTripKeepsLethalUnknownAndFree)
    {
        TempDir dir;
        const TraversabilityMap map = sampleMap();
        saveMapServerMap(map, dir.file("out.yaml"));
        EXPECT_EQ(dir.entries(), (std::vector<std::string>{"out.pgm", "out.yaml"}));
        const TraversabilityMap back = loadMapServerMap(dir.file("out.yaml"));
        EXPECT_EQ(back.geometry(), map.geometry());
        EXPECT_TRUE((back.observedLayer() == map.observedLayer()).all());
        EXPECT_TRUE((back.lethalLayer() == map.lethalLayer()).all());
        for (int y = 0; y < 3; ++y)
            for (int x = 0; x < 4; ++x)
            {
                if (map.observed({x, y}) && !map.lethal({x, y}))
                {
                    EXPECT_EQ(back.probability({x, y}), 1.0F);
                }
            }
        const MapServerMetadata metadata = loadMapServerYaml(dir.file("out.yaml"));
        EXPECT_EQ(metadata.mode, MapMode::Trinary);
        EXPECT_EQ(metadata.occupied_thresh, 0.65);
        EXPECT_EQ(metadata.free_thresh, 0.196);
    }

    TEST(MapServerSave, ScaleRoundTripKeepsQuantisedProbability)
    {
        TempDir dir;
        const TraversabilityMap map = sampleMap();
        MapServerSave options;
        options.mode = MapMode::Scale;
        saveMapServerMap(map, dir.file("out.yaml"), options);
        EXPECT_EQ(dir.entries(), (std::vector<std::string>{"out.png", "out.yaml"}));
        const OccupancyGrid grid = loadMapServerOccupancy(dir.file("out.yaml"));
        EXPECT_TRUE((grid.values == occupancyFromTraversability(map).values).all());  // nav2 reads v exactly
        const TraversabilityMap back = loadMapServerMap(dir.file("out.yaml"));
        EXPECT_EQ(back.geometry(), map.geometry());
        EXPECT_TRUE((back.observedLayer() == map.observedLayer()).all());
        EXPECT_TRUE((back.lethalLayer() == map.lethalLayer()).all());
        EXPECT_NEAR(back.probability({2, 0}), 0.37F, 0.005F);
        EXPECT_NEAR(back.probability({0, 1}), 0.5F, 0.005F);
        EXPECT_NEAR(back.probability({1, 2}), 0.99F, 1e-6F);
        EXPECT_NEAR(back.probability({3, 0}), 0.01F, 1e-6F);  // p = 0 non-lethal is capped at v = 99
        options.mode = MapMode::Raw;
        expectInputError([&] { saveMapServerMap(map, dir.file("raw.yaml"), options); }, {"raw.yaml", "raw"});
    }

    TEST(MapServerSave, FailuresLeaveNoFiles)
    {
        TempDir dir;
        expectInputError([&] { saveMapServerMap(sampleMap(), dir.file("absent/out.yaml")); }, {"absent"});
        EXPECT_TRUE(dir.entries().empty());
        // The image's target is a folder: nothing is written.
        std::filesystem::create_directory(dir.file("out.pgm"));
        expectInputError([&] { saveMapServerMap(sampleMap(), dir.file("out.yaml")); }, {"out.pgm"});
        EXPECT_EQ(dir.entries(), (std::vector<std::string>{"out.pgm"}));
    }

    TEST(RawImageLayer, ReadsPixelValuesFlippedWithGeometry)
    {
        TempDir dir;
        writePgm(dir.file("gt.pgm"), {{255, 0, 128}, {0, 128, 255}});
        writeText(dir.file("gt.yaml"), mapYaml({{"image", "gt.pgm"}, {"mode", "raw"}}));
        const RawImageLayer layer = loadRawImageLayer(dir.file("gt.yaml"));
        EXPECT_EQ(layer.geometry, GridGeometry(0.5, {1.0, -2.0}, 3, 2));
        EXPECT_EQ(layer.metadata.mode, MapMode::Raw);
        EXPECT_EQ(layer.values(0, 1), 255);
        EXPECT_EQ(layer.values(2, 1), 128);
        EXPECT_EQ(layer.values(0, 0), 0);
        EXPECT_EQ(layer.values(2, 0), 255);
        cv::Mat sixteen(1, 1, CV_16UC1, cv::Scalar(1000));
        cv::imwrite(dir.file("wide.png"), sixteen);
        writeText(dir.file("wide.yaml"), mapYaml({{"image", "wide.png"}}));
        expectInputError([&] { loadRawImageLayer(dir.file("wide.yaml")); }, {"wide.png", "8-bit"});
    }
}  // namespace trav::io
