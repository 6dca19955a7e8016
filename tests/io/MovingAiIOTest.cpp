#include "IoTestSupport.h"

#include "trav/io/MovingAiIO.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace trav::io
{
    namespace
    {
        using test::expectInputError;
        using test::TempDir;
        using test::writeText;

        std::string sharedMovingAi(const std::string &name)
        {
            return std::string(TRAV_SHARED_DATA_DIR) + "/movingai/" + name;
        }

        const char *const kHeader = "type octile\nheight 2\nwidth 3\nmap\n";
    }  // namespace

    TEST(MovingAiMap, TerrainRowOrderAndGeometry)
    {
        TempDir dir;
        writeText(dir.file("m.map"), std::string(kHeader) + ".@S\r\nTWG\n");
        MovingAiOptions options;
        options.swamp_probability = 0.4F;
        const TraversabilityMap map = loadMovingAiMap(dir.file("m.map"), 0.5, {2.0, -1.0}, options);
        EXPECT_EQ(map.geometry(), GridGeometry(0.5, {2.0, -1.0}, 3, 2));
        EXPECT_EQ(map.observedCount(), 6U);
        // File row 0 is the top row, y = 1.
        EXPECT_EQ(map.probability({0, 1}), 1.0F);
        EXPECT_FALSE(map.lethal({0, 1}));
        EXPECT_TRUE(map.lethal({1, 1}));
        EXPECT_EQ(map.probability({1, 1}), 0.0F);
        EXPECT_EQ(map.probability({2, 1}), 0.4F);  // swamp
        EXPECT_FALSE(map.lethal({2, 1}));
        EXPECT_TRUE(map.lethal({0, 0}));           // tree
        EXPECT_TRUE(map.lethal({1, 0}));           // water
        EXPECT_EQ(map.probability({2, 0}), 1.0F);  // G
        EXPECT_FALSE(map.lethal({2, 0}));
    }

    TEST(MovingAiMap, HeaderMayGiveWidthFirstAndEndWithBlankLines)
    {
        TempDir dir;
        writeText(dir.file("m.map"), "type octile\nwidth 2\nheight 1\nmap\nO.\n\n\n");
        const TraversabilityMap map = loadMovingAiMap(dir.file("m.map"));
        EXPECT_EQ(map.geometry(), GridGeometry(1.0, {0, 0}, 2, 1));
        EXPECT_TRUE(map.lethal({0, 0}));
        EXPECT_EQ(loadMovingAiMap(dir.file("m.map")).probability({1, 0}), 1.0F);
    }

    TEST(MovingAiMap, MalformedFilesNameFileLineAndField)
    {
        TempDir dir;
        const std::vector<std::tuple<std::string, std::vector<std::string>>> cases = {
            {"", {"line 0", "empty file"}},
            {"typo octile\nheight 2\nwidth 3\nmap\n", {"line 1", "'type'"}},
            {"type tile\nheight 2\nwidth 3\nmap\n", {"line 1", "'type'", "tile"}},
            {"type octile\nheight two\nwidth 3\nmap\n", {"line 2", "'height'", "two"}},
            {"type octile\nheight 0\nwidth 3\nmap\n", {"line 2", "'height'", "positive"}},
            {"type octile\nheight 2\nwidth -3\nmap\n", {"line 3", "'width'", "-3"}},
            {"type octile\nheight 2\nheight 2\nmap\n", {"line 3", "'height'", "twice"}},
            {"type octile\nheight 2\n", {"line 2", "'height' and 'width'"}},
            {"type octile\nheight 2\nwidth 3\nmop\n...\n...\n", {"line 4", "'map'"}},
            {std::string(kHeader) + "...\n..\n", {"line 6", "2 characters", "expected 3", "'width'"}},
            {std::string(kHeader) + "....\n...\n", {"line 5", "4 characters", "'width'"}},
            {std::string(kHeader) + "...\n", {"line 5", "expected 2 map rows", "found 1", "'height'"}},
            {std::string(kHeader) + "...\n...\n...\n", {"line 7", "more map rows", "'height'"}},
            {std::string(kHeader) + "...\n.x.\n", {"line 6", "column 2", "'x'", "unknown terrain character"}},
            {std::string(kHeader) + "...\n..\t\n", {"line 6", "column 3", "0x09"}},
        };
        int i = 0;
        for (const auto &[text, parts] : cases)
        {
            const std::string path = dir.file("bad_" + std::to_string(i++) + ".map");
            writeText(path, text);
            SCOPED_TRACE(text);
            try
            {
                loadMovingAiMap(path);
                ADD_FAILURE() << "expected an InputError";
            }
            catch (const InputError &e)
            {
                const std::string message = e.what();
                EXPECT_NE(message.find(path), std::string::npos) << message;
                for (const std::string &part : parts)
                    EXPECT_NE(message.find(part), std::string::npos) << message << " lacks " << part;
            }
        }
        expectInputError([&] { loadMovingAiMap(dir.file("absent.map")); }, {"absent.map", "does not exist"});
    }

    TEST(MovingAiMap, BadOptionsAndGeometryAreRefused)
    {
        TempDir dir;
        writeText(dir.file("m.map"), std::string(kHeader) + "...\n...\n");
        MovingAiOptions options;
        options.swamp_probability = 1.5F;
        expectInputError([&] { loadMovingAiMap(dir.file("m.map"), 1.0, {0, 0}, options); }, {"swamp_probability"});
        expectInputError([&] { loadMovingAiMap(dir.file("m.map"), 0.0); }, {"m.map", "resolution"});
    }

    TEST(MovingAiMap, SharedBenchmarkMaps)
    {
        if (!std::filesystem::exists(sharedMovingAi("Berlin_1_256.map")))
            GTEST_SKIP() << "shared data not found at " << TRAV_SHARED_DATA_DIR << "/movingai";
        const TraversabilityMap berlin = loadMovingAiMap(sharedMovingAi("Berlin_1_256.map"));
        EXPECT_EQ(berlin.geometry(), GridGeometry(1.0, {0, 0}, 256, 256));
        EXPECT_EQ(berlin.observedCount(), 256U * 256U);
        EXPECT_EQ((berlin.lethalLayer() != 0).count(), 17996);
        EXPECT_TRUE(berlin.lethal({105, 255}));  // file row 0, column 105: '@'
        EXPECT_FALSE(berlin.lethal({105, 0}));   // file row 255, column 105: '.'
        EXPECT_EQ(berlin.probability({0, 255}), 1.0F);

        const TraversabilityMap den = loadMovingAiMap(sharedMovingAi("den520d.map"));
        EXPECT_EQ(den.geometry(), GridGeometry(1.0, {0, 0}, 256, 257));  // height 257, width 256
        EXPECT_FALSE(den.lethal({136, 255}));                            // file row 1, column 136: '.'
        EXPECT_TRUE(den.lethal({136, 1}));                               // file row 255, column 136: 'T'
        EXPECT_TRUE(den.lethal({0, 256}));                               // file row 0, column 0: '@'

        const TraversabilityMap ost = loadMovingAiMap(sharedMovingAi("ost003d.map"), 0.25, {-10.0, 5.0});
        EXPECT_EQ(ost.geometry(), GridGeometry(0.25, {-10.0, 5.0}, 194, 194));
        EXPECT_FALSE(ost.lethal({144, 173}));  // file row 20, column 144: '.'
        EXPECT_TRUE(ost.lethal({144, 20}));    // file row 173, column 144: 'T'
        EXPECT_EQ((ost.lethalLayer() != 0).count(), 16853 + 7569);
    }

    TEST(MovingAiScenarios, ParsesLinesAndConvertsCells)
    {
        TempDir dir;
        writeText(dir.file("s.scen"), "version 1\n"
                                      "0\tmaps/ost003d.map\t194\t194\t144\t20\t150\t25\t7.24264069\n"
                                      "\n"
                                      "3 ost003d.map 194 194 0 193 193 0 300.5\r\n");
        const std::vector<MovingAiScenario> s = loadMovingAiScenarios(dir.file("s.scen"));
        ASSERT_EQ(s.size(), 2U);
        EXPECT_EQ(s[0].bucket, 0);
        EXPECT_EQ(s[0].map, "maps/ost003d.map");
        EXPECT_EQ(s[0].map_width, 194);
        EXPECT_EQ(s[0].start_column, 144);
        EXPECT_EQ(s[0].start_row, 20);
        EXPECT_EQ(s[0].startCell(), (CellIndex{144, 173}));
        EXPECT_EQ(s[0].goalCell(), (CellIndex{150, 168}));
        EXPECT_DOUBLE_EQ(s[0].optimal_length, 7.24264069);
        EXPECT_EQ(s[1].bucket, 3);
        EXPECT_EQ(s[1].startCell(), (CellIndex{0, 0}));
        EXPECT_EQ(s[1].goalCell(), (CellIndex{193, 193}));
        EXPECT_DOUBLE_EQ(s[1].optimal_length, 300.5);
    }

    TEST(MovingAiScenarios, MalformedLinesAreNamed)
    {
        TempDir dir;
        const std::vector<std::tuple<std::string, std::vector<std::string>>> cases = {
            {"", {"empty scenario file"}},
            {"version 1\n0\tm.map\t10\t10\t1\t1\t2\n", {"line 2", "9 fields", "got 7"}},
            {"version 1\n0\tm.map\t10\t10\tx\t1\t2\t2\t1.0\n", {"line 2", "'start x'", "'x'"}},
            {"version 1\n0\tm.map\t10\t10\t1\t1\t2\t2\tlong\n", {"line 2", "'optimal length'"}},
            {"version 1\n0\tm.map\t10\t10\t1\t1\t2\t10\t1.0\n", {"line 2", "goal", "outside"}},
        };
        int i = 0;
        for (const auto &[text, parts] : cases)
        {
            const std::string path = dir.file("bad_" + std::to_string(i++) + ".scen");
            writeText(path, text);
            SCOPED_TRACE(text);
            expectInputError([&] { loadMovingAiScenarios(path); }, {path});
            for (const std::string &part : parts)
                expectInputError([&] { loadMovingAiScenarios(path); }, {part});
        }
    }

    TEST(MovingAiScenarios, SharedScenarioFile)
    {
        const std::string path = sharedMovingAi("ost003d-random-1.scen");
        if (!std::filesystem::exists(path))
            GTEST_SKIP() << "shared data not found at " << path;
        if (std::filesystem::file_size(path) == 0)
            GTEST_SKIP() << path << " is empty in this copy of the shared data";
        for (const MovingAiScenario &s : loadMovingAiScenarios(path))
        {
            EXPECT_EQ(s.map_width, 194);
            EXPECT_EQ(s.map_height, 194);
        }
    }
}  // namespace trav::io
