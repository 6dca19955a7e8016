#include "IoTestSupport.h"

#include "trav/io/AtomicFile.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>

namespace trav::io
{
    namespace
    {
        using test::expectInputError;
        using test::readText;
        using test::TempDir;
        using test::writeText;

        FileWriter textWriter(const std::string &text)
        {
            return [text](const std::string &temp) { writeText(temp, text); };
        }
    }  // namespace

    TEST(AtomicFile, WritesThroughATemporaryWithTheSameExtension)
    {
        TempDir dir;
        std::string seen;
        writeFileAtomically(dir.file("a.png"), [&](const std::string &temp) {
            seen = temp;
            EXPECT_TRUE(std::filesystem::exists(temp));  // created empty, in the same folder
            writeText(temp, "content");
        });
        EXPECT_EQ(std::filesystem::path(seen).parent_path(), dir.path());
        EXPECT_EQ(std::filesystem::path(seen).extension(), ".png");
        EXPECT_EQ(readText(dir.file("a.png")), "content");
        EXPECT_EQ(dir.entries(), (std::vector<std::string>{"a.png"}));
        writeTextFileAtomically(dir.file("a.png"), "replaced");
        EXPECT_EQ(readText(dir.file("a.png")), "replaced");
    }

    TEST(AtomicFile, AThrowingWriterLeavesTheTargetUntouched)
    {
        TempDir dir;
        writeText(dir.file("keep.txt"), "old");
        EXPECT_THROW(writeFileAtomically(dir.file("keep.txt"),
                                         [](const std::string &temp) {
                                             writeText(temp, "half");
                                             throw std::runtime_error("writer failed");
                                         }),
                     std::runtime_error);
        EXPECT_EQ(readText(dir.file("keep.txt")), "old");
        EXPECT_EQ(dir.entries(), (std::vector<std::string>{"keep.txt"}));
        EXPECT_THROW(
            writeFileAtomically(dir.file("new.txt"), [](const std::string &) { throw std::runtime_error("x"); }),
            std::runtime_error);
        EXPECT_EQ(dir.entries(), (std::vector<std::string>{"keep.txt"}));
    }

    TEST(AtomicFile, MissingFolderAndFolderTargetsAreNamed)
    {
        TempDir dir;
        expectInputError([&] { writeTextFileAtomically(dir.file("no/such/file.txt"), "x"); },
                         {dir.file("no/such/file.txt"), "cannot create"});
        std::filesystem::create_directory(dir.file("folder"));
        expectInputError([&] { writeTextFileAtomically(dir.file("folder"), "x"); }, {dir.file("folder"), "folder"});
        EXPECT_EQ(dir.entries(), (std::vector<std::string>{"folder"}));
    }

    TEST(AtomicFile, GroupsAreAllOrNothing)
    {
        TempDir dir;
        writeText(dir.file("a.txt"), "old a");
        EXPECT_THROW(writeFilesAtomically(
                         {{dir.file("a.txt"), textWriter("new a")},
                          {dir.file("b.txt"), [](const std::string &) { throw std::runtime_error("b failed"); }}}),
                     std::runtime_error);
        EXPECT_EQ(readText(dir.file("a.txt")), "old a");
        EXPECT_EQ(dir.entries(), (std::vector<std::string>{"a.txt"}));

        writeFilesAtomically({{dir.file("a.txt"), textWriter("new a")}, {dir.file("b.txt"), textWriter("new b")}});
        EXPECT_EQ(readText(dir.file("a.txt")), "new a");
        EXPECT_EQ(readText(dir.file("b.txt")), "new b");
        EXPECT_EQ(dir.entries(), (std::vector<std::string>{"a.txt", "b.txt"}));
    }
}  // namespace trav::io
