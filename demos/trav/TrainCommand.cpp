// trav train: learns the traversability network (method paper, section III-C) from BEV folders written by
// `trav bev`; writes a model folder (model.yaml + weights.pt), losses.csv, loss_curve.png and a checkpoint.
#include "../app/CliSupport.h"
#include "../app/LocalRanks.h"
#include "Commands.h"
#include "trav/core/Error.h"
#include "trav/io/StagedFolder.h"
#include "trav/online/TrainingPrototypes.h"

#include "trav/learning/DeviceSelection.h"
#include "trav/learning/DistributedTraining.h"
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
            // A data-parallel job: torchrun's environment, or --nproc local ranks started here.
            int nproc = 1;
            int master_port = 0;
            std::string backend = "auto";
            double timeout_s = learning::DistributedOptions{}.timeout_s;
            bool local_batch_norm = false;
        };

        /// The arguments a rank of `--nproc` runs with: these options without --nproc.
        std::vector<std::string> rankArguments(const TrainCommandOptions &cli)
        {
            std::vector<std::string> arguments{"train"};
            for (const std::string &data : cli.data)
                arguments.insert(arguments.end(), {"--data", data});
            arguments.insert(arguments.end(), {"--config", cli.config, "--out", cli.out, "--device", cli.device,
                                               "--backend", cli.backend, "--dist-timeout", std::to_string(cli.timeout_s)});
            if (cli.resume)
                arguments.push_back("--resume");
            if (cli.local_batch_norm)
                arguments.push_back("--local-batch-norm");
            return arguments;
        }

        /// The device of this rank: "cuda" means cuda:LOCAL_RANK in a job (one GPU per local rank).
        std::string rankDevice(const std::string &device, const learning::DistributedOptions &job)
        {
            return job.distributed() && device == "cuda" ? "cuda:" + std::to_string(job.local_rank) : device;
        }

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
            learning::DistributedOptions defaults;
            defaults.backend = cli.backend;
            defaults.timeout_s = cli.timeout_s;
            defaults.sync_batch_norm = !cli.local_batch_norm;
            throwIfInvalid(defaults, "trav train");
            const learning::DistributedOptions job = learning::distributedOptionsFromEnvironment(defaults);
            if (cli.nproc > 1 && job.distributed())
                throw InputError("--nproc " + std::to_string(cli.nproc) + ": this process is already rank " +
                                 std::to_string(job.rank) + " of a job (WORLD_SIZE=" + std::to_string(job.world_size) +
                                 "); use one or the other");
            const learning::TrainingConfig config = learning::loadTrainingConfig(cli.config);
            for (const std::string &data : cli.data)
                io::requireCompleteFolder(data, "--data");
            if (cli.nproc > 1)
            {
                if (cli.resume)
                    learning::requireResumable(cli.out, config);
                else
                    requireEmptyOrAbsent(cli.out);
                app::LocalRanksOptions ranks;
                ranks.processes = cli.nproc;
                ranks.master_port = cli.master_port;
                return app::runLocalRanks(rankArguments(cli), ranks);
            }
            const bool writes = job.rank == 0;
            const std::string device = rankDevice(cli.device, job);
            // A new model folder appears complete or not at all. --resume continues in place: the folder is
            // marked incomplete until the resumed training ends (a resume accepts an unmarked folder). Only rank 0
            // of a job writes.
            std::optional<io::StagedFolder> staged;
            if (!cli.resume && writes)
                staged.emplace(cli.out);
            const std::string out = staged ? staged->path() : cli.out;
            std::shared_ptr<learning::TrainingGroup> group;
            if (job.distributed())
            {
                const c10::Device torch_device = learning::selectDevice(device, "--device");
                std::cout << "trav train: rank " << job.rank << " of " << job.world_size << " (local rank "
                          << job.local_rank << "), backend " << learning::resolveBackend(job, torch_device)
                          << ", device " << device << ", rendezvous " << job.master_address << ":" << job.master_port
                          << std::endl;
                group = learning::TrainingGroup::connect(job, torch_device);
            }
            learning::Trainer trainer(config, cli.data, out, device, group);
            if (cli.resume && writes)
            {
                learning::requireResumable(cli.out, config);  // refused before the folder is touched
                io::markIncomplete(cli.out);
            }
            std::unique_ptr<ProgressBar> bar;
            learning::TrainingResult result;
            try
            {
                result = trainer.run(cli.resume, [&](const learning::TrainingProgress &p) {
                    if (!writes)  // progress is rank 0's to show; the others only notice a SIGINT / SIGTERM
                    {
                        throwIfInterrupted();
                        return;
                    }
                    if (!bar)  // the first report says how many steps this run has left
                        bar = std::make_unique<ProgressBar>("train", static_cast<std::size_t>(p.steps - p.step + 1));
                    bar->advance(1, progressNote(p, config.method));
                });
            }
            catch (const learning::DistributedError &e)
            {
                std::cerr << "trav train: " << e.what() << "\n";
                return kExitNoSolution;  // the job did not finish; rank 0's staged folder is removed
            }
            if (bar)
                bar->finish();
            if (!writes)
            {
                std::cout << result.message << "\n";
                return kExitSuccess;
            }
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
        command->add_option("--nproc", options->nproc,
                            "start this many local ranks of a data-parallel job (as torchrun --nproc-per-node does); "
                            "under torchrun, or with WORLD_SIZE, RANK, MASTER_ADDR, MASTER_PORT set, this process "
                            "is one rank")
            ->check(CLI::Range(1, 256));
        command->add_option("--master-port", options->master_port, "rendezvous port of --nproc (0: a free one)")
            ->check(CLI::Range(0, 65535))
            ->capture_default_str();
        command->add_option("--backend", options->backend, "c10d backend of a job: auto (gloo on CPU, nccl on CUDA), gloo, nccl")
            ->check(CLI::IsMember({"auto", "gloo", "nccl"}))
            ->capture_default_str();
        command->add_option("--dist-timeout", options->timeout_s,
                            "seconds a rank waits for the others (rendezvous and each step) before it fails")
            ->check(CLI::Range(0.001, 86400.0))
            ->capture_default_str();
        command->add_flag("--local-batch-norm", options->local_batch_norm,
                          "batch-norm statistics per rank instead of over the global batch");
        command->callback([options, &run] { run = [options] { return runTrain(*options); }; });
    }
}  // namespace trav::app
