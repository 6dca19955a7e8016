// trav reproduce: the method paper's Table I, Table II and qualitative figure on the project's own simulated
// drives, by one command (demos/app/Reproduction.h).
#include "../app/CliSupport.h"
#include "../app/Reproduction.h"
#include "Commands.h"

#include "trav/sim/Scenario.h"

#include <cstdio>
#include <memory>

namespace trav::app
{
    namespace
    {
        struct ReproduceCli
        {
            ReproductionOptions options;
            std::vector<std::string> scenarios;
            bool no_ablations = false;
        };
    }  // namespace

    void addReproduceCommand(CLI::App &app, CommandRunner &run)
    {
        auto cli = std::make_shared<ReproduceCli>();
        CLI::App *command = app.add_subcommand(
            "reproduce", "simulate, train ours and two baselines, run, score: the paper's Tables I and II -> report.md");
        command->add_option("--out", cli->options.out, "output folder (report.md, report.json, qualitative.png, ...)")
            ->required();
        command->add_flag("--quick", cli->options.quick, "tiny drives and networks (minutes; same code path)");
        command->add_option("--config", cli->options.config,
                            "training config of the full run (default: configs/cpu.yaml, built in)");
        command->add_option("--scenario", cli->scenarios,
                            "scenarios of Table I (repeat; default: paved, mountain-road, offroad-summer, offroad-winter)");
        command->add_option("--train-seed", cli->options.train_seed, "seed of the training worlds")->capture_default_str();
        command->add_option("--test-seed", cli->options.test_seed, "seed of the test worlds")->capture_default_str();
        command->add_flag("--no-ablations", cli->no_ablations, "skip Table II");
        command->add_option("--device", cli->options.device, "cpu, cuda or cuda:N")->capture_default_str();
        command->add_option("--threads", cli->options.threads, "LibTorch CPU threads (0: its default)")->capture_default_str();
        command->callback([cli, &run] {
            run = [cli] {
                ReproductionOptions options = cli->options;
                if (!cli->scenarios.empty())
                {
                    options.scenarios.clear();
                    for (const std::string &name : cli->scenarios)
                        options.scenarios.push_back(sim::parseScenario(name));
                }
                options.ablations = !cli->no_ablations;
                const ReproductionSummary summary = runReproduction(options, [](int step, int steps, const std::string &what) {
                    std::fprintf(stderr, "[%d/%d] %s\n", step, steps, what.c_str());
                });
                std::printf("trav reproduce: %zu rows in %s/report.md (%.1f min)\n", summary.rows.size(),
                            options.out.c_str(), summary.seconds / 60.0);
                for (const ReproductionRow &row : summary.rows)
                    std::printf("  %-3s %-15s %-42s AUROC %.3f  AP %.3f  F1 %.3f\n", row.table.c_str(), row.scenario.c_str(),
                                row.method.c_str(), row.auroc, row.ap, row.f1);
                return kExitSuccess;
            };
        });
    }
}  // namespace trav::app
