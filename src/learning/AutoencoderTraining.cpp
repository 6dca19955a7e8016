// The autoencoder baseline's training (Schmid et al. 2022 on the BEV; ReconstructionNet.h): reconstruct the
// traversed cells only, then learn the error -> traversability mapping from the training frames.
#include "TrainingSteps.h"

#include "trav/learning/ReconstructionNet.h"

#include "AtomicWrite.h"
#include "LossCurve.h"

#include "trav/core/Error.h"

#include <ATen/ATen.h>
#include <c10/core/InferenceMode.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <sstream>

namespace trav::learning
{
    namespace fs = std::filesystem;

    TrainingResult trainAutoencoder(const TrainingConfig &config, const BevDataset &dataset,
                                    const std::vector<std::size_t> &train_frames, const std::string &out_dir,
                                    const c10::Device &device, bool resume, const ProgressCallback &progress)
    {
        if (resume)
            throw InputError("training: --resume is not supported for method schmid-autoencoder (train it again)");
        const auto started = std::chrono::steady_clock::now();
        std::error_code error;
        fs::create_directories(out_dir, error);
        if (error)
            throw InputError(out_dir + ": cannot create (" + error.message() + ")");
        writeTextAtomically((fs::path(out_dir) / "training.yaml").string(), toYaml(config));

        at::manual_seed(config.seed);
        ReconstructionNet net(config.network);
        net->to(device);
        torch::optim::Adam optimizer(net->parameters(),
                                     torch::optim::AdamOptions(config.learning_rate).weight_decay(config.weight_decay));
        const auto batch = static_cast<std::size_t>(config.batch_size);
        const auto batches_per_epoch = static_cast<std::int64_t>((train_frames.size() + batch - 1) / batch);
        const std::int64_t steps_per_epoch = config.max_steps_per_epoch > 0
                                                 ? std::min<std::int64_t>(batches_per_epoch, config.max_steps_per_epoch)
                                                 : batches_per_epoch;
        const std::int64_t total_steps = steps_per_epoch * config.epochs;
        std::int64_t step = 0, bevs = 0;
        std::ostringstream csv;
        csv << "epoch,step,l_reconstruction,lr\n" << std::setprecision(9);
        LossSeries curve{"L_reconstruction (traversed cells)", {}};
        TrainingResult result;
        for (int epoch = 0; epoch < config.epochs; ++epoch)
        {
            std::mt19937_64 rng(config.seed * 1000003ull + static_cast<std::uint64_t>(epoch));
            std::vector<std::size_t> order = train_frames;
            std::shuffle(order.begin(), order.end(), rng);
            net->train();
            for (std::int64_t b = 0; b < steps_per_epoch; ++b)
            {
                std::vector<at::Tensor> inputs, labels;
                for (std::size_t i = static_cast<std::size_t>(b) * batch; i < std::min(order.size(), (b + 1) * batch); ++i)
                {
                    BevSample sample = dataset.load(order[i]);
                    augment(sample, config.augmentation, rng);
                    inputs.push_back(sample.input);
                    labels.push_back(sample.label);
                }
                const at::Tensor input = at::stack(inputs).to(device);
                const at::Tensor traversed = at::stack(labels).eq(kLabelTraversable).to(device, at::kFloat);
                const at::Tensor errors = reconstructionError(net->forward(input), input);
                const at::Tensor loss = (errors * traversed).sum() / traversed.sum().clamp_min(1.0);
                const double value = loss.item<double>();
                if (!std::isfinite(value))
                {
                    result.diverged = true;
                    result.message = "training diverged at epoch " + std::to_string(epoch + 1) + ", step " +
                                     std::to_string(step + 1) + " (reconstruction loss not finite); try a smaller learning_rate";
                    result.steps = step;
                    return result;
                }
                const double fraction = total_steps > 0 ? static_cast<double>(step) / static_cast<double>(total_steps) : 0.0;
                const double lr = setLearningRate(optimizer, config.learning_rate * std::pow(1.0 - fraction, config.poly_power));
                optimizer.zero_grad();
                loss.backward();
                optimizer.step();
                ++step;
                bevs += input.size(0);
                csv << epoch << ',' << step << ',' << value << ',' << lr << '\n';
                curve.values.push_back(value);
                result.final_loss = value;
                if (progress)
                {
                    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
                    TrainingProgress p;
                    p.epoch = epoch;
                    p.epochs = config.epochs;
                    p.step = step;
                    p.steps = total_steps;
                    p.loss = value;
                    p.learning_rate = lr;
                    p.bevs_per_second = elapsed > 0 ? static_cast<double>(bevs) / elapsed : 0.0;
                    p.eta_s = elapsed / static_cast<double>(step) * static_cast<double>(total_steps - step);
                    progress(p);
                }
            }
            result.epochs_done = epoch + 1;
        }

        // The mapping: the errors of (a seeded sample of) the traversed cells of every training frame.
        net->eval();
        std::vector<float> samples;
        at::Generator generator = at::detail::createCPUGenerator(config.seed * 7919ull + 17ull);
        {
            c10::InferenceMode guard;
            for (std::size_t index : train_frames)
            {
                const BevSample sample = dataset.load(index);
                const at::Tensor input = sample.input.unsqueeze(0).to(device);
                const at::Tensor errors = reconstructionError(net->forward(input), input).reshape({-1, 1}).to(at::kCPU);
                const at::Tensor picked = samplePixels(errors, sample.label.reshape({-1}).eq(kLabelTraversable),
                                                       config.baseline.error_samples_per_frame, generator)
                                              .contiguous();
                const float *values = picked.data_ptr<float>();
                samples.insert(samples.end(), values, values + picked.numel());
            }
        }
        const ErrorSurvival mapping = ErrorSurvival::fromSamples(std::move(samples));
        net->to(c10::Device(c10::kCPU));
        saveReconstructionModel(net, mapping, out_dir);
        writeTextAtomically((fs::path(out_dir) / "losses.csv").string(), csv.str());
        writeLossCurve((fs::path(out_dir) / "loss_curve.png").string(), {curve});
        result.steps = step;
        result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
        result.bevs_per_second = result.seconds > 0 ? static_cast<double>(bevs) / result.seconds : 0.0;
        result.model_dir = out_dir;
        std::ostringstream message;
        message << "trained the autoencoder baseline " << result.epochs_done << " epochs (" << step
                << " steps), final reconstruction loss " << result.final_loss << "; median traversed error "
                << mapping.quantiles()[50];
        result.message = message.str();
        return result;
    }
}  // namespace trav::learning
