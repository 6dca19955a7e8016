#include "trav/learning/Trainer.h"

#include "trav/learning/BevDataset.h"
#include "trav/learning/ContrastiveLosses.h"
#include "trav/learning/DeviceSelection.h"
#include "trav/learning/FeatureQueue.h"
#include "trav/learning/KMeans.h"
#include "trav/learning/ModelFiles.h"
#include "trav/learning/TraversabilityNet.h"

#include "AtomicWrite.h"
#include "DataParallel.h"
#include "LossCurve.h"
#include "TrainingSteps.h"
#include "ValidationScore.h"

#include "trav/learning/RegionMasks.h"

#include "trav/core/Error.h"

#include <ATen/ATen.h>
#include <ATen/Parallel.h>
#include <torch/optim/adam.h>
#include <torch/serialize.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <random>
#include <sstream>
#include <thread>

namespace trav::learning
{
    namespace fs = std::filesystem;

    namespace
    {
        constexpr const char *kCheckpointDir = "checkpoint";
        constexpr const char *kOptimizerFile = "optimizer.pt";
        constexpr const char *kStateFile = "state.yaml";
        constexpr const char *kLossesFile = "losses.csv";
        constexpr const char *kBestDir = "best";  // under checkpoint/: the best validation epoch's model
        constexpr double kValidationGain = 1e-4;   // a validation AUROC must beat the best by this to count
        constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

        /// One row of losses.csv.
        struct StepLog
        {
            int epoch = 0;
            std::int64_t step = 0;
            double lambda = 0, l_contrast = 0, l_cluster = 0, l_unlabel = 0, loss = 0, lr = 0;
            double val_auroc = kNaN;  ///< on an epoch's last step when it was validated, else NaN (empty in the file)
            double l_colour = 0;      ///< LossConfig::colour_invariance's term (unweighted); last, so older files read
        };

        std::string lossesCsv(const std::vector<StepLog> &log)
        {
            std::ostringstream csv;
            csv << "epoch,step,lambda,l_contrast,l_cluster,l_unlabel,loss,lr,val_auroc,l_colour\n" << std::setprecision(9);
            for (const auto &s : log)
            {
                csv << s.epoch << "," << s.step << "," << s.lambda << "," << s.l_contrast << "," << s.l_cluster << ","
                    << s.l_unlabel << "," << s.loss << "," << s.lr << ",";
                if (std::isfinite(s.val_auroc))
                    csv << s.val_auroc;
                csv << "," << s.l_colour << "\n";
            }
            return csv.str();
        }

        std::vector<StepLog> readLossesCsv(const std::string &path)
        {
            std::vector<StepLog> log;
            std::ifstream in(path);
            std::string line;
            if (!std::getline(in, line))
                return log;
            while (std::getline(in, line))
            {
                std::vector<std::string> fields;
                std::istringstream row(line);
                for (std::string field; std::getline(row, field, ',');)
                    fields.push_back(field);
                if (fields.size() < 8)
                    continue;
                try
                {
                    StepLog s;
                    s.epoch = std::stoi(fields[0]);
                    s.step = std::stoll(fields[1]);
                    s.lambda = std::stod(fields[2]);
                    s.l_contrast = std::stod(fields[3]);
                    s.l_cluster = std::stod(fields[4]);
                    s.l_unlabel = std::stod(fields[5]);
                    s.loss = std::stod(fields[6]);
                    s.lr = std::stod(fields[7]);
                    if (fields.size() > 8 && !fields[8].empty())
                        s.val_auroc = std::stod(fields[8]);
                    if (fields.size() > 9 && !fields[9].empty())
                        s.l_colour = std::stod(fields[9]);
                    log.push_back(s);
                }
                catch (const std::exception &)
                {
                    // a row cut short by a killed run: the rows of its epoch are dropped on resume anyway
                }
            }
            return log;
        }

        /// Copies the parameters and buffers of `from` into `to` (same architecture; any devices).
        void copyWeights(TraversabilityNet &from, TraversabilityNet &to)
        {
            at::NoGradGuard no_grad;
            auto parameters = to->named_parameters();
            for (const auto &p : from->named_parameters())
                parameters[p.key()].copy_(p.value());
            auto buffers = to->named_buffers();
            for (const auto &b : from->named_buffers())
                buffers[b.key()].copy_(b.value());
        }

        /// The seed of one epoch position's augmentation (splitmix64 of seed, epoch and position).
        std::uint64_t augmentationSeed(std::uint64_t seed, int epoch, std::size_t position)
        {
            std::uint64_t z = seed * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(epoch) * 0xBF58476D1CE4E5B9ull +
                              static_cast<std::uint64_t>(position) * 0x94D049BB133111EBull;
            z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
            z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
            return z ^ (z >> 31);
        }

        /// FNV-1a over the bytes of every parameter and buffer, in the module's order.
        std::uint64_t parameterFingerprint(torch::nn::Module &module)
        {
            std::uint64_t hash = 1469598103934665603ull;
            const auto mix = [&](const at::Tensor &t) {
                const at::Tensor bytes = t.detach().cpu().contiguous();
                const auto *data = static_cast<const unsigned char *>(bytes.data_ptr());
                for (std::size_t i = 0, n = static_cast<std::size_t>(bytes.nbytes()); i < n; ++i)
                    hash = (hash ^ data[i]) * 1099511628211ull;
            };
            for (const at::Tensor &p : module.parameters())
                mix(p);
            for (const at::Tensor &b : module.buffers())
                mix(b);
            return hash;
        }

        bool sameNetwork(const NetworkConfig &a, const NetworkConfig &b)
        {
            return a.backbone == b.backbone && a.channels == b.channels && a.feature_dim == b.feature_dim &&
                   a.base_width == b.base_width && a.bev_rows == b.bev_rows && a.bev_cols == b.bev_cols &&
                   std::abs(a.resolution - b.resolution) < 1e-12;
        }
    }  // namespace

    void requireResumable(const std::string &out_dir, const TrainingConfig &config)
    {
        const fs::path out(out_dir);
        const std::string state_file = (out / kCheckpointDir / kStateFile).string();
        if (!fs::is_regular_file(state_file))
            throw InputError(state_file + ": missing: nothing to resume in " + out_dir);
        const fs::path saved_file = out / "training.yaml";
        if (!fs::is_regular_file(saved_file))
            throw InputError(saved_file.string() + ": missing: cannot tell whether the config is the one of the run "
                                                   "to resume");
        // The same run may go on for more epochs; every other setting must be the saved one.
        const TrainingConfig saved = loadTrainingConfig(saved_file.string());
        TrainingConfig same_length = config;
        same_length.epochs = saved.epochs;
        std::istringstream in(toYaml(saved));
        std::istringstream wanted(toYaml(same_length));
        std::string saved_line;
        std::string wanted_line;
        while (true)
        {
            const bool more_saved = static_cast<bool>(std::getline(in, saved_line));
            const bool more_wanted = static_cast<bool>(std::getline(wanted, wanted_line));
            if (!more_saved && !more_wanted)
                return;
            if (more_saved != more_wanted || saved_line != wanted_line)
                throw InputError(saved_file.string() + ": the run to resume was trained with another config ('" +
                                 (more_saved ? saved_line : "") + "', now '" +
                                 (more_wanted ? wanted_line : "") + "'); --resume continues the same run, only "
                                 "training.epochs may grow");
        }
    }

    Trainer::Trainer(const TrainingConfig &config, const std::vector<std::string> &data_dirs, std::string out_dir,
                     const std::string &device, std::shared_ptr<TrainingGroup> group)
        : config_(config), data_dirs_(data_dirs), out_dir_(std::move(out_dir)), device_(device), group_(std::move(group))
    {
        throwIfInvalid(config_, "training config");
        selectDevice(device_, "training device");
        if (group_ && config_.method == TrainingMethod::SchmidAutoencoder)
            throw InputError("training: the schmid-autoencoder baseline trains in one process only (its loss is not "
                             "the global batch's over ranks); run it without a distributed job");
        if (data_dirs_.empty())
            throw InputError("training: no BEV folder given");
        const BevDataset dataset(data_dirs_, config_.network);
        const DatasetSplit split = dataset.splitByTime(config_.train_fraction, config_.validation_fraction);
        train_frames_ = split.train;
        validation_frames_ = split.validation;
        test_frames_ = split.test;
        if (train_frames_.empty())
            throw InputError("training: the training part (" + std::to_string(config_.train_fraction) + " of " +
                             std::to_string(dataset.size()) + " frames) is empty");
        // Before any work: without a traversable label (the wheel tracks) every method has nothing to learn from.
        long traversable = 0;
        bool counted = true;
        for (const std::size_t index : train_frames_)
        {
            counted = counted && dataset.frame(index).traversable_cells >= 0;
            traversable += std::max(0L, dataset.frame(index).traversable_cells);
        }
        if (counted && traversable == 0)
            throw InputError("training: the " + std::to_string(train_frames_.size()) +
                             " training frames of the BEV folder(s) hold no traversable label (index.csv "
                             "traversable_cells): do their drives have poses (the wheel tracks need them)?");
    }

    const std::vector<std::size_t> &Trainer::testFrames() const
    {
        return test_frames_;
    }

    const std::vector<std::size_t> &Trainer::validationFrames() const
    {
        return validation_frames_;
    }

    TrainingResult Trainer::run(bool resume, const ProgressCallback &progress)
    {
        const auto started = std::chrono::steady_clock::now();
        const c10::Device device = selectDevice(device_, "training device");
        TrainingGroup *const group = group_.get();
        const int world = group != nullptr ? group->worldSize() : 1;
        const int rank = group != nullptr ? group->rank() : 0;
        const bool writes = rank == 0;  // rank 0 alone reads the checkpoint, validates and writes the folder
        if (config_.threads > 0)
            at::set_num_threads(config_.threads);
        else if (group != nullptr && group->options().local_world_size > 1)
            at::set_num_threads(static_cast<int>(std::max(
                1u, std::thread::hardware_concurrency() / static_cast<unsigned>(group->options().local_world_size))));
        const BevDataset dataset(data_dirs_, config_.network);
        if (config_.method == TrainingMethod::SchmidAutoencoder)
            return trainAutoencoder(config_, dataset, train_frames_, out_dir_, device, resume, progress);
        RegionMaskOptions regions;  // V-STRONG's masks (TrainingMethod::JungMaskContrast)
        regions.region_size = std::max(2, static_cast<int>(std::lround(config_.baseline.region_size / config_.network.resolution)));
        regions.ruler = config_.baseline.region_ruler;
        regions.iterations = config_.baseline.region_iterations;
        const fs::path out(out_dir_);
        const fs::path checkpoint = out / kCheckpointDir;
        if (writes)
        {
            std::error_code error;
            fs::create_directories(checkpoint, error);
            if (error)
                throw InputError(checkpoint.string() + ": cannot create (" + error.message() + ")");
        }

        // Deterministic initialisation: LibTorch's default generator draws the initial weights.
        at::manual_seed(config_.seed);
        TraversabilityNet net(config_.network);
        torch::optim::Adam optimizer(net->parameters(),
                                     torch::optim::AdamOptions(config_.learning_rate).weight_decay(config_.weight_decay));
        int first_epoch = 0;
        // The best validation AUROC so far, the last epoch that raised it by more than kValidationGain (early
        // stopping counts from there) and the saved model's epoch: the latest within kValidationGain of the best,
        // since a self-supervised validation often saturates (1.0) and the later model has trained longer.
        // Epochs are 1-based; 0 = none.
        double best_auroc = kNaN;
        int improved_epoch = 0;
        int best_epoch = 0;
        std::vector<StepLog> log;
        if (resume && writes)
        {
            requireResumable(out_dir_, config_);
            const std::string state_file = (checkpoint / kStateFile).string();
            const NetworkConfig saved = readModelConfig(checkpoint.string());
            if (!sameNetwork(saved, config_.network))
                throw InputError(checkpoint.string() + ": the checkpoint's network differs from the config's; cannot resume");
            TraversabilityNet loaded = loadNetwork(checkpoint.string(), c10::Device(c10::kCPU));
            copyWeights(loaded, net);
            try
            {
                torch::load(optimizer, (checkpoint / kOptimizerFile).string());
                const YAML::Node state = YAML::LoadFile(state_file);
                first_epoch = state["epochs_done"].as<int>();
                if (state["best_validation_auroc"] && state["best_epoch"] && state["improved_epoch"])
                {
                    best_auroc = state["best_validation_auroc"].as<double>();
                    best_epoch = state["best_epoch"].as<int>();
                    improved_epoch = state["improved_epoch"].as<int>();
                }
            }
            catch (const std::exception &e)
            {
                throw InputError(checkpoint.string() + ": unreadable checkpoint (" + e.what() + ")");
            }
            log = readLossesCsv((out / kLossesFile).string());
            log.erase(std::remove_if(log.begin(), log.end(), [&](const StepLog &s) { return s.epoch >= first_epoch; }),
                      log.end());
        }
        if (group != nullptr)
        {
            // Every rank starts from rank 0's weights, optimizer state and place in the run.
            broadcastModule(*net, *group);
            if (resume)
                broadcastOptimizer(optimizer, *group);
            const std::vector<double> place = broadcastValues(
                {static_cast<double>(first_epoch), best_auroc, static_cast<double>(best_epoch),
                 static_cast<double>(improved_epoch)},
                *group);
            first_epoch = static_cast<int>(place[0]);
            best_auroc = place[1];
            best_epoch = static_cast<int>(place[2]);
            improved_epoch = static_cast<int>(place[3]);
            if (group->options().sync_batch_norm)
                net->synchroniseBatchNorm(group_);
        }
        net->to(device);
        // The optimizer's state follows the parameters (after a resume it was loaded on the CPU).
        for (auto &state : optimizer.state())
        {
            auto &adam = static_cast<torch::optim::AdamParamState &>(*state.second);
            adam.exp_avg(adam.exp_avg().to(device));
            adam.exp_avg_sq(adam.exp_avg_sq().to(device));
            if (adam.max_exp_avg_sq().defined())
                adam.max_exp_avg_sq(adam.max_exp_avg_sq().to(device));
        }
        if (writes)
            writeTextAtomically((out / "training.yaml").string(), toYaml(config_));

        const std::size_t epoch_frames = padToWorld(train_frames_, world).size();
        const auto batches_per_epoch = static_cast<std::int64_t>(stepsPerEpoch(epoch_frames, world, config_.batch_size));
        const std::size_t bucket_bytes =
            group != nullptr ? static_cast<std::size_t>(group->options().bucket_mib * 1024.0 * 1024.0) : 0;
        const std::int64_t steps_per_epoch = config_.max_steps_per_epoch > 0
                                                 ? std::min<std::int64_t>(batches_per_epoch, config_.max_steps_per_epoch)
                                                 : batches_per_epoch;
        const std::int64_t total_steps = steps_per_epoch * config_.epochs;
        std::int64_t step = steps_per_epoch * first_epoch;

        const int d = config_.network.feature_dim;
        FeatureQueue queue_trav(config_.loss.queue_capacity, d);
        FeatureQueue queue_untrav(config_.loss.queue_capacity, d);
        std::vector<at::Tensor> prototypes_trav, prototypes_untrav;
        KMeansOptions kmeans_options;
        kmeans_options.iterations = config_.loss.kmeans_iterations;

        const std::vector<std::size_t> validation_frames =
            evenlySpaced(validation_frames_, static_cast<std::size_t>(config_.validation_max_frames));
        double last_auroc = kNaN;

        TrainingResult result;
        result.epochs_done = first_epoch;
        std::int64_t bevs = 0;
        const auto run_started = std::chrono::steady_clock::now();
        for (int epoch = first_epoch; epoch < config_.epochs; ++epoch)
        {
            // Everything random in an epoch follows from (seed, epoch), so a resumed run repeats it.
            std::mt19937_64 rng(config_.seed * 1000003ull + static_cast<std::uint64_t>(epoch));
            at::Generator generator = at::detail::createCPUGenerator(config_.seed * 7919ull + static_cast<std::uint64_t>(epoch));
            std::vector<std::size_t> order = train_frames_;
            std::shuffle(order.begin(), order.end(), rng);
            order = padToWorld(std::move(order), world);
            const LossConfig &terms = config_.loss;
            const double lambda = terms.use_contrast ? lossWeight(epoch, config_.loss.warmup_epochs) : 1.0;
            net->train();
            for (std::int64_t b = 0; b < steps_per_epoch; ++b)
            {
                std::vector<at::Tensor> inputs, labels, observed;
                const BatchShard shard = shardOfStep(order.size(), world, rank, config_.batch_size, static_cast<std::size_t>(b));
                for (std::size_t i = shard.first; i < shard.last; ++i)
                {
                    BevSample sample = dataset.load(order[i]);
                    // Each position of the epoch augments alike whichever rank loads it.
                    std::mt19937_64 sample_rng(augmentationSeed(config_.seed, epoch, i));
                    augment(sample, config_.augmentation, sample_rng);
                    if (config_.method == TrainingMethod::JungMaskContrast)
                        sample.label = regionLabels(sample.input.slice(0, 0, 3), sample.label, regions);
                    inputs.push_back(sample.input);
                    labels.push_back(sample.label);
                    observed.push_back(sample.observed);
                }
                const at::Tensor input = at::stack(inputs).to(device);
                const at::Tensor label = at::stack(labels).reshape({-1});
                const at::Tensor seen = at::stack(observed).reshape({-1});
                const at::Tensor features = net->forward(input).permute({0, 2, 3, 1}).reshape({-1, d});
                const int most = config_.loss.pixels_per_class;
                // Drawn over the global batch (every rank's frames), so the loss is the global batch's.
                const at::Tensor z_trav = sampleGlobalPixels(features, label.eq(kLabelTraversable), most, generator, group);
                const at::Tensor z_untrav =
                    sampleGlobalPixels(features, label.eq(kLabelNonTraversable), most, generator, group);
                const at::Tensor z_unlabel = sampleGlobalPixels(features, label.eq(kLabelUnlabelled).logical_and(seen),
                                                                most, generator, group);  // observed cells only
                queue_trav.push(z_trav);
                queue_untrav.push(z_untrav);
                const bool prototype_terms = terms.use_cluster || terms.use_unlabel;
                if (prototype_terms && (prototypes_trav.empty() || step % config_.loss.recluster_every_steps == 0) &&
                    queue_trav.size() > 0 && queue_untrav.size() > 0)
                {
                    // Eq. 6: M clusterings of each queue.
                    prototypes_trav = prototypeHierarchy(queue_trav.contents(), config_.loss.cluster_counts,
                                                         config_.loss.min_samples_per_prototype, kmeans_options, generator);
                    prototypes_untrav = prototypeHierarchy(queue_untrav.contents(), config_.loss.cluster_counts,
                                                           config_.loss.min_samples_per_prototype, kmeans_options, generator);
                    if (group != nullptr)
                    {
                        // Every rank clustered the same queues with the same generator; rank 0's centres are
                        // broadcast so that no rounding difference (another GPU, another kernel) can set them apart.
                        std::vector<at::Tensor> centres = prototypes_trav;
                        centres.insert(centres.end(), prototypes_untrav.begin(), prototypes_untrav.end());
                        group->broadcast(centres, 0);
                    }
                }
                const double tau = config_.loss.tau;
                const at::Tensor zero = z_trav.sum() * 0.0;  // keeps the graph when a term is off
                const at::Tensor l_contrast = terms.use_contrast ? contrastLoss(z_trav, z_untrav, tau) : zero;  // eq. 5
                at::Tensor l_cluster = zero, l_unlabel = zero;
                if (!prototypes_trav.empty())
                {
                    if (terms.use_cluster)
                        l_cluster = clusterLoss(z_trav, z_untrav, prototypes_trav, prototypes_untrav,
                                                config_.loss.negative_prototypes, tau, generator);  // eq. 8
                    if (terms.use_unlabel)
                        l_unlabel = unlabelLoss(z_unlabel, prototypes_trav, prototypes_untrav, config_.loss.sigma,
                                                generator);  // eq. 9-11
                }
                at::Tensor l_colour = zero;
                if (terms.colour_invariance > 0.0)  // not the paper's: see LossConfig::colour_invariance
                    l_colour = colourInvarianceLoss(net, input, features, most, generator);
                const at::Tensor loss =
                    l_contrast + lambda * (l_cluster + l_unlabel) + terms.colour_invariance * l_colour;  // eq. 12 (+)
                StepLog entry;
                entry.epoch = epoch;
                entry.step = step + 1;
                entry.lambda = lambda;
                entry.l_contrast = l_contrast.item<double>();
                entry.l_cluster = l_cluster.item<double>();
                entry.l_unlabel = l_unlabel.item<double>();
                entry.l_colour = l_colour.item<double>();
                entry.loss = loss.item<double>();
                if (!std::isfinite(entry.loss) || !std::isfinite(entry.l_cluster) || !std::isfinite(entry.l_unlabel))
                {
                    std::ostringstream message;
                    message << "training diverged at epoch " << epoch + 1 << ", step " << step + 1
                            << ": loss = " << entry.loss << " (contrast " << entry.l_contrast << ", cluster "
                            << entry.l_cluster << ", unlabel " << entry.l_unlabel << "); stopped, the last good checkpoint ("
                            << result.epochs_done << " epochs) is kept in " << checkpoint.string()
                            << "; try a smaller learning_rate";
                    result.diverged = true;
                    result.message = message.str();
                    result.steps = step;
                    result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
                    if (writes)
                        writeTextAtomically((out / kLossesFile).string(), lossesCsv(log));
                    return result;
                }
                const double fraction = total_steps > 0 ? static_cast<double>(step) / static_cast<double>(total_steps) : 0.0;
                entry.lr = setLearningRate(optimizer, config_.learning_rate * std::pow(1.0 - fraction, config_.poly_power));
                optimizer.zero_grad();
                loss.backward();
                if (group != nullptr)
                    allreduceGradients(net->parameters(), *group, bucket_bytes);  // the global loss's gradient
                optimizer.step();
                ++step;
                bevs += input.size(0) * world;
                log.push_back(entry);
                if (progress)
                {
                    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - run_started).count();
                    TrainingProgress p;
                    p.epoch = epoch;
                    p.epochs = config_.epochs;
                    p.step = step;
                    p.steps = total_steps;
                    p.lambda = lambda;
                    p.l_contrast = entry.l_contrast;
                    p.l_cluster = entry.l_cluster;
                    p.l_unlabel = entry.l_unlabel;
                    p.loss = entry.loss;
                    p.learning_rate = entry.lr;
                    p.bevs_per_second = elapsed > 0 ? static_cast<double>(bevs) / elapsed : 0.0;
                    const std::int64_t done_here = step - steps_per_epoch * first_epoch;
                    p.eta_s = done_here > 0 ? elapsed / static_cast<double>(done_here) * static_cast<double>(total_steps - step) : 0.0;
                    p.validation_auroc = last_auroc;
                    p.rank = rank;
                    progress(p);
                }
                result.final_loss = entry.loss;
            }
            result.epochs_done = epoch + 1;
            bool stop_early = false;
            if (!validation_frames.empty() && queue_trav.size() > 0)
            {
                // The traversable prototypes of this moment; a run without the prototype terms clusters its
                // queue for the validation alone (the finest level).
                at::Tensor bank = prototypes_trav.empty()
                                      ? prototypeHierarchy(queue_trav.contents(), {config_.loss.cluster_counts.back()},
                                                           config_.loss.min_samples_per_prototype, kmeans_options,
                                                           generator)
                                            .front()
                                      : at::cat(prototypes_trav);
                if (writes)
                    last_auroc = validate(net, dataset, validation_frames, bank, device).auroc;
                if (group != nullptr)
                    last_auroc = broadcastValues({last_auroc}, *group)[0];
                if (!log.empty())
                    log.back().val_auroc = last_auroc;
                // Only the method's own model competes: not an epoch of eq. 12's warm-up (lambda < 1), whose
                // self-supervised validation is already high because the labelled classes are easy to separate.
                const bool candidate = lambda >= 1.0 || epoch + 1 == config_.epochs;
                if (candidate && std::isfinite(last_auroc))
                {
                    if (improved_epoch == 0 || last_auroc > best_auroc + kValidationGain)
                        improved_epoch = epoch + 1;
                    if (best_epoch == 0 || last_auroc > best_auroc)
                        best_auroc = last_auroc;
                    if (last_auroc >= best_auroc - kValidationGain)
                    {
                        best_epoch = epoch + 1;
                        if (writes)
                            saveModel(net, (checkpoint / kBestDir).string());
                    }
                }
                stop_early = config_.early_stopping_patience > 0 && improved_epoch > 0 &&
                             epoch + 1 - improved_epoch >= config_.early_stopping_patience && epoch + 1 < config_.epochs;
            }
            if (writes && ((epoch + 1) % config_.checkpoint_every_epochs == 0 || epoch + 1 == config_.epochs || stop_early))
            {
                saveModel(net, checkpoint.string());
                const std::string optimizer_file = (checkpoint / kOptimizerFile).string();
                writeTextAtomically(optimizer_file, serialisedBytes([&](std::ostream &bytes) { torch::save(optimizer, bytes); },
                                                                    optimizer_file));
                std::ostringstream state;
                state << "epochs_done: " << epoch + 1 << "\nsteps_done: " << step << "\nseed: " << config_.seed << "\n"
                      << std::setprecision(9);
                if (best_epoch > 0)
                    state << "best_validation_auroc: " << best_auroc << "\nbest_epoch: " << best_epoch
                          << "\nimproved_epoch: " << improved_epoch << "\n";
                writeTextAtomically((checkpoint / kStateFile).string(), state.str());
                writeTextAtomically((out / kLossesFile).string(), lossesCsv(log));
            }
            if (stop_early)
            {
                result.stopped_early = true;
                break;
            }
        }
        result.steps = step;
        const double training_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - run_started).count();
        result.bevs_per_second = training_s > 0 ? static_cast<double>(bevs) / training_s : 0.0;
        result.best_validation_auroc = best_epoch > 0 ? best_auroc : kNaN;
        result.best_epoch = best_epoch;
        result.weights_fingerprint = parameterFingerprint(*net);
        if (group != nullptr)
        {
            // Guard of the data-parallel contract: every rank must end with rank 0's weights.
            const at::Tensor mine = at::tensor({static_cast<std::int64_t>(result.weights_fingerprint)},
                                               at::TensorOptions().dtype(at::kLong));
            for (const at::Tensor &theirs : group->allgather(group->backend() == "nccl" ? mine.to(device) : mine))
                if (theirs.cpu().item<std::int64_t>() != mine.item<std::int64_t>())
                    throw DistributedError("distributed training, rank " + std::to_string(rank) +
                                           ": the ranks ended with different weights (a bug: please report it)");
        }
        if (!writes)
        {
            result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
            result.message = "rank " + std::to_string(rank) + " of " + std::to_string(world) + ": trained " +
                             std::to_string(result.epochs_done) + " epochs (" + std::to_string(step) +
                             " steps); rank 0 writes the model";
            return result;
        }
        net->to(c10::Device(c10::kCPU));
        if (best_epoch > 0 && fs::is_regular_file(checkpoint / kBestDir / "model.yaml"))
        {
            TraversabilityNet best = loadNetwork((checkpoint / kBestDir).string(), c10::Device(c10::kCPU));
            copyWeights(best, net);  // the saved model is the best validation epoch's
        }
        saveModel(net, out_dir_);
        net->to(device);
        writeTextAtomically((out / kLossesFile).string(), lossesCsv(log));
        std::vector<LossSeries> series(4);
        series[0].name = "L_contrast";
        series[1].name = "L_cluster";
        series[2].name = "L_unlabel";
        series[3].name = "L (eq. 12)";
        for (const auto &s : log)
        {
            series[0].values.push_back(s.l_contrast);
            series[1].values.push_back(s.l_cluster);
            series[2].values.push_back(s.l_unlabel);
            series[3].values.push_back(s.loss);
        }
        LossSeries validation;
        validation.name = "validation AUROC";
        for (const auto &s : log)
            if (std::isfinite(s.val_auroc))
                validation.values.push_back(s.val_auroc);
        writeLossCurve((out / "loss_curve.png").string(), series, validation);
        result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
        result.model_dir = out_dir_;
        std::ostringstream message;
        if (first_epoch >= config_.epochs)
            message << "nothing to train: the checkpoint already holds " << first_epoch << " of " << config_.epochs
                    << " epochs; model rewritten";
        else
            message << "trained " << result.epochs_done << " epochs (" << step << " steps), final loss " << result.final_loss;
        if (result.stopped_early)
            message << "; stopped early: " << config_.early_stopping_patience << " epochs without a better validation AUROC";
        if (best_epoch > 0)
            message << "; the model is epoch " << best_epoch << "'s (validation AUROC " << std::setprecision(4)
                    << best_auroc << " on " << validation_frames.size() << " held-out training frames)";
        result.message = message.str();
        return result;
    }
}  // namespace trav::learning
