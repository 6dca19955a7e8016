// trav train: learns the traversability network (method paper, section III-C) from BEV folders written by
// `trav bev`; writes a model folder (model.yaml + weights.pt), losses.csv, loss_curve.png and a checkpoint.
#include "../app/CliSupport.h"
#include "Commands.h"
#include "trav/io/StagedFolder.h"
#include "trav/online/TrainingPrototypes.h"

#include "trav/learning/Trainer.h"
#include "trav/learning/TrainingConfig.h"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace trav::app
{
    namespace
    {
        struct TrainCommandOptions
        {
            std::vector<std::string> data;
            std::string config;
            std::string out;
            std::string device = "cpu";
            bool resume = false;
        };

        std::string progressNote(const learning::TrainingProgress &p, learning::TrainingMethod method)
        {
            char note[256];
            if (method != learning::TrainingMethod::Trav)
            {
                std::snprintf(note, sizeof note, "epoch %d/%d  L %.4f (%s)  %.2f BEV/s  ETA %.0f s", p.epoch + 1,
                              p.epochs, p.loss, learning::toString(method), p.bevs_per_second, p.eta_s);
                return note;
            }
            std::snprintf(note, sizeof note,
                          "epoch %d/%d  L %.4f = contrast %.4f + %.2f (cluster %.4f + unlabel %.4f)  %.2f BEV/s  ETA %.0f s",
                          p.epoch + 1, p.epochs, p.loss, p.l_contrast, p.lambda, p.l_cluster, p.l_unlabel,
                          p.bevs_per_second, p.eta_s);
            std::string text = note;
            if (std::isfinite(p.validation_auroc))
            {
                std::snprintf(note, sizeof note, "  val AUROC %.3f", p.validation_auroc);
                text += note;
            }
            return text;
        }

        int runTrain(const TrainCommandOptions &cli)
        {
            const learning::TrainingConfig config = learning::loadTrainingConfig(cli.config);
            for (const std::string &data : cli.data)
                io::requireCompleteFolder(data, "--data");
            // A new model folder appears complete or not at all. --resume continues in place: the folder is
            // marked incomplete until the resumed training ends (a resume accepts an unmarked folder).
            std::optional<io::StagedFolder> staged;
            if (!cli.resume)
                staged.emplace(cli.out);
            const std::string out = staged ? staged->path() : cli.out;
            learning::Trainer trainer(config, cli.data, out, cli.device);
            if (cli.resume)
            {
                learning::requireResumable(cli.out, config);  // refused before the folder is touched
                io::markIncomplete(cli.out);
            }
            std::unique_ptr<ProgressBar> bar;
            const learning::TrainingResult result = trainer.run(cli.resume, [&](const learning::TrainingProgress &p) {
                if (!bar)  // the first report says how many steps this run has left
                    bar = std::make_unique<ProgressBar>("train", static_cast<std::size_t>(p.steps - p.step + 1));
                bar->advance(1, progressNote(p, config.method));
            });
            if (bar)
                bar->finish();
            if (result.diverged)
            {
                std::cerr << "trav train: " << result.message << "\n";
                return kExitNoSolution;
            }
            std::cout << result.message << ", " << result.bevs_per_second << " BEVs/s; model in " << cli.out << "\n";
            const auto finish = [&] {
                if (staged)
                    staged->commit();
                else
                    io::markComplete(cli.out);
                return kExitSuccess;
            };
            if (config.method == learning::TrainingMethod::SchmidAutoencoder)
                return finish();  // scored by its reconstruction error, no prototypes
            // The training set's prototypes, for `trav run --prototypes fixed` (the paper's ablation) and
            // `trav predict`; V-STRONG scores by the similarity to the mean trajectory feature: one prototype.
            online::TrainingPrototypeOptions prototypes;
            prototypes.train_fraction = config.train_fraction;
            prototypes.seed = config.seed;
            if (config.method == learning::TrainingMethod::JungMaskContrast)
                prototypes.prototypes = 1;
            const online::TrainingSetPrototypes training_set =
                online::trainingPrototypes(result.model_dir, cli.data, prototypes);
            online::saveTrainingSetPrototypes(training_set, result.model_dir);
            std::cout << "training-set prototypes: " << training_set.bank.size() << " in " << cli.out
                      << "/prototypes.json\n";
            if (training_set.mapping)
            {
                const online::SimilarityMappingFit &fit = *training_set.mapping;
                std::cout << "similarity -> T: logistic, centre " << fit.mapping.centre << ", width " << fit.mapping.width
                          << " (fitted on " << fit.traversable << " traversable and " << fit.non_traversable
                          << " non-traversable labelled pixels; mean T " << fit.mean_traversable << " / "
                          << fit.mean_non_traversable << ") in " << cli.out << "/"
                          << online::kSimilarityMappingFile << "\n";
            }
            else
                std::cout << training_set.mapping_note << "; trav run maps similarity linearly\n";
            return finish();
        }
    }  // namespace

    void addTrainCommand(CLI::App &app, CommandRunner &run)
    {
        auto options = std::make_shared<TrainCommandOptions>();
        CLI::App *command = app.add_subcommand(
            "train", "learn the traversability features (section III-C) from BEV folders; writes a model folder");
        command->add_option("--data", options->data, "BEV folder(s) written by `trav bev --out`; repeat for several")
            ->required();
        command->add_option("--config", options->config, "training config (configs/paper.yaml, configs/cpu.yaml)")
            ->required();
        command->add_option("--out", options->out, "model folder (model.yaml, weights.pt, losses.csv, checkpoint/)")
            ->required();
        command->add_option("--device", options->device, "cpu, cuda or cuda:N")->capture_default_str();
        command->add_flag("--resume", options->resume, "continue from MODEL_DIR/checkpoint with the same config");
        command->callback([options, &run] { run = [options] { return runTrain(*options); }; });
    }
}  // namespace trav::app
