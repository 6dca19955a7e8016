// trav predict: a trained model (the paper's network, or a baseline of its Table I) over every frame of a BEV
// folder, offline, writing trav-drive/1 predictions that `trav eval` scores.
#include "../app/CliSupport.h"
#include "../app/OfflinePrediction.h"
#include "Commands.h"

#include "trav/io/StagedFolder.h"

#include <cstdio>
#include <memory>

namespace trav::app
{
    void addPredictCommand(CLI::App &app, CommandRunner &run)
    {
        auto options = std::make_shared<OfflinePredictionOptions>();
        CLI::App *command = app.add_subcommand(
            "predict", "score every frame of a BEV folder with a model offline (the baselines of Table I run this way)");
        command->add_option("--data", options->data, "BEV folder written by `trav bev --out`")->required();
        command->add_option("--model", options->model,
                            "model folder (trav train --out): an autoencoder baseline, or a feature model with "
                            "prototypes.json (ours, V-STRONG)")
            ->required();
        command->add_option("--out", options->out, "output folder: traversability/<stem>.png, run.json")->required();
        command->add_option("--method", options->method, "method name in run.json (default: the model's)");
        command->add_option("--similarity-mapping", options->similarity_mapping,
                            "similarity -> T: linear (default, (cosine + 1) / 2), model (the logistic mapping trav "
                            "train fitted on the training labels) or a similarity_mapping.json");
        command->add_option("--device", options->device, "cpu, cuda or cuda:N")->capture_default_str();
        command->add_option("--threads", options->threads, "LibTorch CPU threads (0: its default)")->capture_default_str();
        command->callback([options, &run] {
            run = [options] {
                io::requireCompleteFolder(options->data, "--data");
                io::requireCompleteFolder(options->model, "--model");
                io::StagedFolder out(options->out);
                OfflinePredictionOptions staged = *options;
                staged.out = out.path();
                std::unique_ptr<ProgressBar> bar;
                const OfflinePredictionSummary summary = predictOffline(staged, [&](std::size_t done, std::size_t total) {
                    if (!bar)
                        bar = std::make_unique<ProgressBar>("predict", total);
                    bar->advance(1);
                    (void)done;
                });
                if (bar)
                    bar->finish();
                out.commit();
                std::printf("trav predict: %zu frames (%s), %.1f ms per frame; outputs in %s\n", summary.frames,
                            summary.method.c_str(), summary.ms_per_frame, options->out.c_str());
                return kExitSuccess;
            };
        });
    }
}  // namespace trav::app
