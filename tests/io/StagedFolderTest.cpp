// io::StagedFolder: a folder appears under its name complete or not at all.
#include "IoTestSupport.h"

#include "trav/io/StagedFolder.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>
#include <vector>

namespace trav::io
{
    namespace
    {
        namespace fs = std::filesystem;
        using test::expectInputError;
        using test::readText;
        using test::TempDir;
        using test::writeText;
    }  // namespace

    TEST(StagedFolder, TheTargetAppearsOnlyOnCommit)
    {
        TempDir dir;
        const std::string target = dir.file("run");
        {
            StagedFolder out(target);
            EXPECT_TRUE(fs::is_directory(out.path()));
            EXPECT_TRUE(fs::is_empty(out.path()));
            EXPECT_EQ(fs::path(out.path()).parent_path(), dir.path());  // beside the target: the rename is atomic
            writeText(out.path() + "/a.txt", "complete");
            EXPECT_FALSE(fs::exists(target));
            out.commit();
            EXPECT_TRUE(out.committed());
        }
        EXPECT_EQ(readText(target + "/a.txt"), "complete");
        EXPECT_EQ(dir.entries(), std::vector<std::string>{"run"});  // no staging folder left
    }

    TEST(StagedFolder, AFailureLeavesNothing)
    {
        TempDir dir;
        const std::string target = dir.file("data");
        try
        {
            StagedFolder out(target);
            writeText(out.path() + "/frame0.png", "half");
            throw std::runtime_error("frame 3 is corrupt");
        }
        catch (const std::runtime_error &)
        {
        }
        EXPECT_TRUE(dir.entries().empty());
        fs::create_directory(target);  // an empty target folder is fine and is replaced
        StagedFolder out(target);
        writeText(out.path() + "/x", "1");
        out.commit();
        EXPECT_EQ(readText(target + "/x"), "1");
    }

    TEST(StagedFolder, ANonEmptyTargetIsRefusedUnlessReplacing)
    {
        TempDir dir;
        const std::string target = dir.file("model");
        fs::create_directory(target);
        writeText(target + "/old.txt", "old");
        expectInputError([&] { StagedFolder out(target); }, {target, "not empty"});
        writeText(dir.file("file"), "x");
        expectInputError([&] { StagedFolder out(dir.file("file")); }, {"file", "is a file"});
        {
            StagedFolder out(target, /*replace_existing=*/true);
            writeText(out.path() + "/new.txt", "new");
            EXPECT_EQ(readText(target + "/old.txt"), "old");  // untouched until commit
            out.commit();
        }
        EXPECT_FALSE(fs::exists(target + "/old.txt"));
        EXPECT_EQ(readText(target + "/new.txt"), "new");
        EXPECT_EQ(dir.entries(), (std::vector<std::string>{"file", "model"}));
    }

    TEST(StagedFolder, StagingOfADeadProcessIsRemoved)
    {
        TempDir dir;
        // What `kill -9` leaves: a staging folder of a process that is gone (pid 999999999 cannot exist on Linux).
        const fs::path abandoned = dir.path() / ".out.partial-999999999";
        fs::create_directory(abandoned);
        writeText((abandoned / "half.png").string(), "x");
        const fs::path other = dir.path() / ".other.partial-999999999";  // another target's: left alone
        fs::create_directory(other);
        StagedFolder out(dir.file("out"));
        EXPECT_FALSE(fs::exists(abandoned));
        EXPECT_TRUE(fs::exists(other));
    }
}  // namespace trav::io
