#include "IoTestSupport.h"

#include "trav/io/MapServerIO.h"
#include "trav/io/RecordedMapIO.h"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <random>

namespace trav::io
{
    namespace
    {
        using test::expectInputError;
        using test::readText;
        using test::TempDir;
        using test::writeText;

        /// A map with every kind of cell, probabilities from a seeded generator.
        TraversabilityMap randomMap(int size_x, int size_y)
        {
            TraversabilityMap map(GridGeometry(0.15, {-3.7, 12.25}, size_x, size_y));
            std::mt19937 random(7);
            for (int y = 0; y < size_y; ++y)
                for (int x = 0; x < size_x; ++x)
                {
                    const std::uint32_t kind = random() % 10;
                    const float p = static_cast<float>(random() % 1000001) / 1e6F;
                    if (kind == 0)
                        continue;  // unobserved
                    map.setObserved({x, y}, kind == 1 ? 0.0F : p, kind == 1);
                }
            map.setObserved({0, 0}, 1.0F);
            map.setObserved({1, 0}, 0.0F);
            return map;
        }

        void expectSameMap(const TraversabilityMap &a, const TraversabilityMap &b, float tolerance)
        {
            EXPECT_EQ(a.geometry(), b.geometry());
            EXPECT_TRUE((a.observedLayer() == b.observedLayer()).all());
            EXPECT_TRUE((a.lethalLayer() == b.lethalLayer()).all());
            EXPECT_LE((a.probabilityLayer() - b.probabilityLayer()).abs().maxCoeff(), tolerance);
        }

        /// Saves a small recorded map, then lets the test spoil one part of it.
        struct RecordedFixture
        {
            TempDir dir;
            std::string yaml = dir.file("rec.yaml");
            RecordedFixture()
            {
                saveRecordedMap(randomMap(5, 4), yaml);
            }
            void replaceInYaml(const std::string &from, const std::string &to) const
            {
                std::string text = readText(yaml);
                const std::size_t at = text.find(from);
                ASSERT_NE(at, std::string::npos) << from;
                text.replace(at, from.size(), to);
                writeText(yaml, text);
            }
        };
    }  // namespace

    TEST(RecordedMap, RoundTripIsExactUpToProbabilityQuantisation)
    {
        TempDir dir;
        const TraversabilityMap map = randomMap(37, 23);
        saveRecordedMap(map, dir.file("rec.yaml"));
        EXPECT_EQ(dir.entries(),
                  (std::vector<std::string>{"rec.pgm", "rec.yaml", "rec_lethal.png", "rec_probability.png"}));
        const TraversabilityMap back = loadRecordedMap(dir.file("rec.yaml"));
        expectSameMap(map, back, 1e-5F);  // the brief asks 1e-4; the format gives 7.7e-6
        EXPECT_EQ(back.probability({0, 0}), 1.0F);
        EXPECT_EQ(back.probability({1, 0}), 0.0F);
        EXPECT_TRUE(back.observed({1, 0}));
    }

    TEST(RecordedMap, IsAlsoAValidMapServerMap)
    {
        TempDir dir;
        const TraversabilityMap map = randomMap(9, 6);
        saveRecordedMap(map, dir.file("rec.yaml"));
        const TraversabilityMap trinary = loadMapServerMap(dir.file("rec.yaml"));
        EXPECT_EQ(trinary.geometry(), map.geometry());
        EXPECT_TRUE((trinary.observedLayer() == map.observedLayer()).all());
        EXPECT_TRUE((trinary.lethalLayer() == map.lethalLayer()).all());
        const std::string text = readText(dir.file("rec.yaml"));
        EXPECT_NE(text.find("format: trav-map/1"), std::string::npos);
        EXPECT_NE(text.find("resolution: 0.15\n"), std::string::npos);
        EXPECT_NE(text.find("origin: [-3.7, 12.25, 0.0]"), std::string::npos);
    }

    TEST(RecordedMap, TrinaryImageMayBePng)
    {
        TempDir dir;
        const TraversabilityMap map = randomMap(8, 7);
        RecordedMapSave options;
        options.trinary_png = true;
        saveRecordedMap(map, dir.file("rec.yaml"), options);
        EXPECT_EQ(dir.entries(),
                  (std::vector<std::string>{"rec.png", "rec.yaml", "rec_lethal.png", "rec_probability.png"}));
        expectSameMap(loadRecordedMap(dir.file("rec.yaml")), map, 1e-5F);
        const TraversabilityMap trinary = loadMapServerMap(dir.file("rec.yaml"));
        EXPECT_TRUE((trinary.observedLayer() == map.observedLayer()).all());
        EXPECT_TRUE((trinary.lethalLayer() == map.lethalLayer()).all());
    }

    TEST(RecordedMap, ImagesUseTheDocumentedEncoding)
    {
        TempDir dir;
        TraversabilityMap map(GridGeometry(1.0, {0, 0}, 2, 2));
        map.setObserved({0, 0}, 0.5F);
        map.setObserved({1, 0}, 0.0F, true);
        map.setObserved({0, 1}, 1.0F);
        saveRecordedMap(map, dir.file("m.yaml"));
        const cv::Mat p = cv::imread(dir.file("m_probability.png"), cv::IMREAD_UNCHANGED);
        const cv::Mat lethal = cv::imread(dir.file("m_lethal.png"), cv::IMREAD_UNCHANGED);
        ASSERT_EQ(p.type(), CV_16UC1);
        ASSERT_EQ(lethal.type(), CV_8UC1);
        // Row 0 is the top (y = 1).
        EXPECT_EQ(p.at<std::uint16_t>(1, 0), 32767);  // round(0.5 * 65534)
        EXPECT_EQ(p.at<std::uint16_t>(1, 1), 0);
        EXPECT_EQ(p.at<std::uint16_t>(0, 0), 65534);
        EXPECT_EQ(p.at<std::uint16_t>(0, 1), 65535);  // unobserved
        EXPECT_EQ(lethal.at<std::uint8_t>(1, 1), 255);
        EXPECT_EQ(lethal.at<std::uint8_t>(1, 0), 0);
    }

    TEST(RecordedMap, LoadMapDispatchesByKind)
    {
        TempDir dir;
        const TraversabilityMap map = randomMap(6, 5);
        saveRecordedMap(map, dir.file("rec.yaml"));
        expectSameMap(loadMap(dir.file("rec.yaml")), map, 1e-5F);
        EXPECT_TRUE(isRecordedMap(dir.file("rec.yaml")));

        saveMapServerMap(map, dir.file("plain.yaml"));
        EXPECT_FALSE(isRecordedMap(dir.file("plain.yaml")));
        const TraversabilityMap plain = loadMap(dir.file("plain.yaml"));
        EXPECT_TRUE((plain.lethalLayer() == map.lethalLayer()).all());
        EXPECT_EQ(plain.probability({0, 0}), 1.0F);

        writeText(dir.file("tiny.MAP"), "type octile\nheight 1\nwidth 2\nmap\n.@\n");
        const TraversabilityMap tiny = loadMap(dir.file("tiny.MAP"));
        EXPECT_EQ(tiny.geometry(), GridGeometry(1.0, {0, 0}, 2, 1));
        EXPECT_TRUE(tiny.lethal({1, 0}));
    }

    TEST(RecordedMap, BadTravBlocksAreNamed)
    {
        {
            RecordedFixture f;
            f.replaceInYaml("format: trav-map/1", "format: trav-map/9");
            expectInputError([&] { loadRecordedMap(f.yaml); }, {f.yaml, "'trav.format'", "trav-map/9"});
        }
        {
            RecordedFixture f;
            f.replaceInYaml("  format: trav-map/1\n", "");
            expectInputError([&] { loadRecordedMap(f.yaml); }, {f.yaml, "'trav.format'", "missing"});
        }
        {
            RecordedFixture f;
            f.replaceInYaml("  probability: \"rec_probability.png\"\n", "");
            expectInputError([&] { loadRecordedMap(f.yaml); }, {f.yaml, "'trav.probability'", "missing"});
        }
        {
            RecordedFixture f;
            f.replaceInYaml("  lethal: \"rec_lethal.png\"\n", "  lethal: [a]\n");
            expectInputError([&] { loadRecordedMap(f.yaml); }, {f.yaml, "'trav.lethal'", "wrong type"});
        }
        {
            RecordedFixture f;
            f.replaceInYaml("trav:\n  format: trav-map/1", "trav: 3\nunused:\n  format: trav-map/1");
            expectInputError([&] { loadRecordedMap(f.yaml); }, {f.yaml, "'trav'", "mapping"});
        }
        {
            RecordedFixture f;
            f.replaceInYaml("resolution: 0.15", "resolution: -1");
            expectInputError([&] { loadRecordedMap(f.yaml); }, {f.yaml, "'resolution'"});
        }
        {
            TempDir dir;
            saveMapServerMap(randomMap(3, 3), dir.file("plain.yaml"));
            expectInputError([&] { loadRecordedMap(dir.file("plain.yaml")); }, {"plain.yaml", "'trav'", "missing"});
        }
    }

    TEST(RecordedMap, BadImagesAreNamed)
    {
        {
            RecordedFixture f;
            std::filesystem::remove(f.dir.file("rec_probability.png"));
            expectInputError([&] { loadRecordedMap(f.yaml); },
                             {"rec_probability.png", "'trav.probability'", "does not exist"});
        }
        {
            RecordedFixture f;
            writeText(f.dir.file("rec_lethal.png"), "garbage");
            expectInputError([&] { loadRecordedMap(f.yaml); }, {"rec_lethal.png", "'trav.lethal'", "not a PNG"});
        }
        {
            RecordedFixture f;
            cv::imwrite(f.dir.file("rec_probability.png"), cv::Mat(4, 5, CV_8UC1, cv::Scalar(3)));
            expectInputError([&] { loadRecordedMap(f.yaml); }, {"rec_probability.png", "16-bit"});
        }
        {
            RecordedFixture f;
            cv::imwrite(f.dir.file("rec_lethal.png"), cv::Mat(4, 6, CV_8UC1, cv::Scalar(0)));
            expectInputError([&] { loadRecordedMap(f.yaml); }, {"rec_lethal.png", "6 x 4", "5 x 4"});
        }
        {
            RecordedFixture f;
            cv::Mat lethal(4, 5, CV_8UC1, cv::Scalar(0));
            lethal.at<std::uint8_t>(0, 2) = 7;
            cv::imwrite(f.dir.file("rec_lethal.png"), lethal);
            expectInputError([&] { loadRecordedMap(f.yaml); },
                             {"rec_lethal.png", "column 2, row 0", "cell (2, 3)", "is 7"});
        }
        {
            RecordedFixture f;
            cv::imwrite(f.dir.file("rec_probability.png"), cv::Mat(4, 5, CV_16UC1, cv::Scalar(65535)));
            cv::imwrite(f.dir.file("rec_lethal.png"), cv::Mat(4, 5, CV_8UC1, cv::Scalar(255)));
            expectInputError([&] { loadRecordedMap(f.yaml); }, {"rec_lethal.png", "unobserved"});
        }
    }

    TEST(RecordedMap, FailedSavesLeaveNoFiles)
    {
        TempDir dir;
        expectInputError([&] { saveRecordedMap(randomMap(3, 3), dir.file("nowhere/rec.yaml")); }, {"nowhere"});
        EXPECT_TRUE(dir.entries().empty());
        // The lethal image's target is a folder: nothing at all is written.
        std::filesystem::create_directory(dir.file("rec_lethal.png"));
        expectInputError([&] { saveRecordedMap(randomMap(3, 3), dir.file("rec.yaml")); }, {"rec_lethal.png", "folder"});
        EXPECT_EQ(dir.entries(), (std::vector<std::string>{"rec_lethal.png"}));
    }
}  // namespace trav::io
