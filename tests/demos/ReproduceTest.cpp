// trav reproduce --quick end to end: every scenario of Table I gets its three methods (ours with and without
// the LiDAR override), Table II its six rows, the figure its tiles, and every number is a real score in [0, 1].
#include "app/Reproduction.h"

#include "trav/core/Error.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>

namespace trav::app
{
    namespace fs = std::filesystem;

    TEST(Reproduction, QuickRunWritesBothTablesTheFigureAndTheCommands)
    {
        const fs::path out = fs::temp_directory_path() / ("trav_reproduce_" + std::to_string(::getpid()));
        fs::remove_all(out);
        ReproductionOptions options;
        options.out = out.string();
        options.quick = true;
        options.threads = 1;
        int last_step = 0, steps = 0;
        const ReproductionSummary summary = runReproduction(options, [&](int step, int total, const std::string &) {
            EXPECT_EQ(step, last_step + 1);
            last_step = step;
            steps = total;
        });
        EXPECT_EQ(last_step, steps);  // the step count announced is the one done

        std::map<std::string, int> per_scenario;
        int table2 = 0;
        for (const ReproductionRow &row : summary.rows)
        {
            for (const double v : {row.auroc, row.ap, row.f1, row.precision, row.recall, row.fpr, row.fnr, row.coverage})
            {
                EXPECT_GE(v, 0.0) << row.scenario << " " << row.method;
                EXPECT_LE(v, 1.0) << row.scenario << " " << row.method;
            }
            EXPECT_TRUE(fs::is_regular_file(out / row.prediction / "eval" / "metrics.json")) << row.prediction;
            if (row.table == "I")
                ++per_scenario[row.scenario];
            else
                ++table2;
        }
        const std::map<std::string, int> expected = {
            {"paved", 4}, {"mountain-road", 4}, {"offroad-summer", 4}, {"offroad-winter", 4}};
        EXPECT_EQ(per_scenario, expected);
        EXPECT_EQ(table2, 6);  // L1, L1+L2, L1+L3, L2+L3, fixed, adaptive

        std::ifstream report_file(out / "report.md");
        const std::string report((std::istreambuf_iterator<char>(report_file)), std::istreambuf_iterator<char>());
        for (const char *text : {"## Table I", "## Table II", "Schmid et al. 2022", "Jung et al. 2024", "qualitative.png",
                                 "trav simulate --scenario offroad-winter --seed 101", "trav train --data", "trav eval --drive",
                                 "LibTorch"})
            EXPECT_NE(report.find(text), std::string::npos) << text;
        // The commands can be run again as shown: they name the folders under --out (not the staging folder the run
        // wrote in), and every folder they wrote is complete, so that the next command of the list accepts it.
        EXPECT_EQ(report.find(".partial-"), std::string::npos);
        EXPECT_NE(report.find("trav bev --drive " + (out / "drives").string()), std::string::npos);
        // Table I's methods train once, each on the training drives of all four scenarios.
        std::string all_training_drives;
        for (const char *scenario : {"paved", "mountain-road", "offroad-summer", "offroad-winter"})
            all_training_drives += " --data " + (out / "bev" / (std::string(scenario) + "-train")).string();
        for (const char *model : {"ours", "schmid", "jung"})
        {
            EXPECT_NE(report.find("trav train" + all_training_drives + " --config " + (out / "configs").string() + "/" +
                                  model + ".yaml"),
                      std::string::npos)
                << model;
            EXPECT_TRUE(fs::is_regular_file(out / "models" / model / "model.yaml")) << model;
        }
        for (const char *kind : {"drives", "bev", "models", "runs"})
            for (const auto &entry : fs::directory_iterator(out / kind))
                EXPECT_TRUE(fs::is_regular_file(entry.path() / "trav.complete")) << entry.path();
        const cv::Mat figure = cv::imread((out / "qualitative.png").string());
        EXPECT_EQ(figure.cols, 5 * 200);  // BEV, ground truth, Schmid, Jung, ours
        EXPECT_EQ(figure.rows, 4 * 200);  // one row per scenario
        std::ifstream json_file(out / "report.json");
        const nlohmann::json json = nlohmann::json::parse(json_file);
        EXPECT_EQ(json.at("rows").size(), summary.rows.size());
        EXPECT_EQ(json.at("format"), "trav-reproduction/1");

        // The test worlds are never the training worlds; a used output folder is refused.
        EXPECT_THROW(runReproduction(options), InputError);
        options.out = (out / "again").string();
        options.test_seed = options.train_seed;
        EXPECT_THROW(runReproduction(options), InputError);
        EXPECT_FALSE(fs::exists(out / "again"));
        fs::remove_all(out);
    }
}  // namespace trav::app
