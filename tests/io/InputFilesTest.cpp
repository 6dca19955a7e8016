// The checks every reader shares: YAML files (src/common/YamlFile.h) and image headers
// (trav/core/InputLimits.h), each against a hand-made file.
#include "../../src/common/YamlFile.h"
#include "IoTestSupport.h"
#include "TempDir.h"
#include "trav/core/InputLimits.h"

#include <opencv2/imgcodecs.hpp>

#include <gtest/gtest.h>

#include <fstream>

namespace trav::io::test
{
    namespace
    {
        std::string write(const trav::test::TempDir &dir, const std::string &name, const std::string &text)
        {
            const std::string path = dir.file(name);
            std::ofstream(path, std::ios::binary) << text;
            return path;
        }
    }  // namespace

    TEST(YamlFile, ReadsAValidDocument)
    {
        const trav::test::TempDir dir;
        const YAML::Node root = yaml_file::load(write(dir, "ok.yaml", "a: {b: [1, 2], c: '[[['}\nd: 3 # [[[\n"), "ok");
        EXPECT_EQ(root["a"]["b"][1].as<int>(), 2);
        EXPECT_EQ(root["a"]["c"].as<std::string>(), "[[[");  // brackets in quotes and comments do not nest
        EXPECT_EQ(root["d"].as<int>(), 3);
    }

    TEST(YamlFile, RefusesRepeatedKeysAtAnyDepthNamingTheField)
    {
        const trav::test::TempDir dir;
        expectInputError([&] { yaml_file::load(write(dir, "top.yaml", "a: 1\nb: 2\na: 3\n"), "top.yaml"); },
                         {"top.yaml", "field 'a' is given twice"});
        expectInputError([&] { yaml_file::load(write(dir, "deep.yaml", "x:\n  - {k: 1, k: 2}\n"), "deep.yaml"); },
                         {"deep.yaml", "field 'x[0].k' is given twice"});
    }

    TEST(YamlFile, RefusesKeysThatAreNoPlainNames)
    {
        // A libFuzzer finding (tests/fuzz, training_config): `? bev_col0s: 300` is a key that is a map, and the
        // readers' key.as<std::string>() threw yaml-cpp's exception instead of an InputError.
        const trav::test::TempDir dir;
        expectInputError([&] { yaml_file::load(write(dir, "map.yaml", "network:\n  ? a: 1\n  : 2\n"), "map.yaml"); },
                         {"map.yaml", "line 2", "a key in 'network' must be a plain name"});
        expectInputError([&] { yaml_file::load(write(dir, "null.yaml", "a: 1\n: 2\n"), "null.yaml"); },
                         {"null.yaml", "line 2", "a key must be a plain name"});
    }

    TEST(YamlFile, RefusesWhatWouldExhaustTheParserOrTheWalk)
    {
        const trav::test::TempDir dir;
        expectInputError([&] { yaml_file::load(write(dir, "nested.yaml", std::string(100000, '[')), "nested.yaml"); },
                         {"nested.yaml", "kMaxNestingDepth"});
        // Nine levels of ten aliases each: 10^9 nodes once expanded, 300 bytes on disk.
        std::string laughs = "l0: &l0 [x, x, x, x, x, x, x, x, x, x]\n";
        for (int level = 1; level <= 9; ++level)
        {
            const std::string previous = "*l" + std::to_string(level - 1);
            laughs += "l" + std::to_string(level) + ": &l" + std::to_string(level) + " [";
            for (int i = 0; i < 10; ++i)
                laughs += (i == 0 ? "" : ", ") + previous;
            laughs += "]\n";
        }
        expectInputError([&] { yaml_file::load(write(dir, "laughs.yaml", laughs), "laughs.yaml"); },
                         {"laughs.yaml", "kMaxYamlNodes"});
        expectInputError([&] { yaml_file::load(write(dir, "syntax.yaml", "a: [1, 2\n"), "syntax.yaml"); },
                         {"syntax.yaml", "line"});
        expectInputError([&] { yaml_file::load(dir.str(), "a folder"); }, {"a folder", "not a regular file"});
        expectInputError([&] { yaml_file::load(dir.file("absent.yaml"), "absent"); }, {"absent", "does not exist"});
    }

    TEST(ImageHeaders, GiveTheSizeOfEveryFormatOpenCvWritesWithoutDecoding)
    {
        const trav::test::TempDir dir;
        const cv::Mat image(37, 53, CV_8UC3, cv::Scalar(10, 20, 30));
        for (const char *extension : {".png", ".jpg", ".tiff", ".bmp", ".ppm"})
        {
            const std::string path = dir.file(std::string("image") + extension);
            ASSERT_TRUE(cv::imwrite(path, image)) << extension;
            const std::optional<ImageSize> size = imageSizeFromHeader(path);
            ASSERT_TRUE(size.has_value()) << extension;
            EXPECT_EQ(size->width, 53) << extension;
            EXPECT_EQ(size->height, 37) << extension;
            EXPECT_NO_THROW(requireImageWithinLimits(path, path));
        }
        EXPECT_FALSE(imageSizeFromHeader(write(dir, "text.png", "not an image")).has_value());
        expectInputError([&] { requireImageWithinLimits(dir.file("text.png"), "text.png"); }, {"text.png", "not a PNG"});
        // A netpbm header of 10^5 x 10^5 pixels and no body: refused by its header alone.
        const std::string huge = write(dir, "huge.pgm", "P5\n# comment\n100000 100000\n255\n");
        EXPECT_EQ(imageSizeFromHeader(huge)->width, 100000);
        expectInputError([&] { requireImageWithinLimits(huge, "huge.pgm"); }, {"huge.pgm", "100000 x 100000", "kMaxImagePixels"});
    }
}  // namespace trav::io::test
