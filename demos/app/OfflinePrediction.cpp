#include "OfflinePrediction.h"

#include "CliSupport.h"
#include "LiveRun.h"

#include "trav/core/Error.h"
#include "trav/eval/PredictionImage.h"
#include "trav/io/AtomicFile.h"
#include "trav/learning/BevDataset.h"
#include "trav/learning/ModelFiles.h"
#include "trav/learning/ReconstructionNet.h"
#include "trav/learning/TrainingConfig.h"
#include "trav/learning/TraversabilityModel.h"
#include "trav/online/PrototypeBank.h"
#include "trav/online/TraversabilityCostLayer.h"

#include <ATen/ATen.h>
#include <ATen/Parallel.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include <chrono>
#include <filesystem>
#include <optional>

namespace trav::app
{
    namespace fs = std::filesystem;

    namespace
    {
        /// The method the model was trained with (its training.yaml, written by the trainer); "trav" for a model
        /// folder without one.
        std::string trainedMethod(const std::string &model_dir)
        {
            const fs::path file = fs::path(model_dir) / "training.yaml";
            return fs::is_regular_file(file) ? learning::toString(learning::loadTrainingConfig(file.string()).method) : "trav";
        }

        cv::Mat toMat(const at::Tensor &plane)
        {
            const at::Tensor values = plane.to(at::kCPU).to(at::kFloat).contiguous();
            return cv::Mat(static_cast<int>(values.size(0)), static_cast<int>(values.size(1)), CV_32F,
                           const_cast<float *>(values.data_ptr<float>()))
                .clone();
        }
    }  // namespace

    std::string OfflinePredictionOptions::validate() const
    {
        if (data.empty())
            return "data: required";
        if (model.empty())
            return "model: required";
        if (out.empty())
            return "out: required";
        if (std::string problem = threadsProblem(threads); !problem.empty())
            return problem;
        return "";
    }

    OfflinePredictionSummary predictOffline(const OfflinePredictionOptions &options,
                                            const std::function<void(std::size_t, std::size_t)> &progress)
    {
        throwIfInvalid(options, "trav predict");
        if (options.threads > 0)
            at::set_num_threads(options.threads);
        learning::InferenceOptions inference;
        inference.device = options.device;

        // Either model kind, and the network config it was trained with.
        std::optional<learning::ReconstructionModel> autoencoder;
        std::optional<learning::TraversabilityModel> features;
        std::optional<online::PrototypeBank> bank;
        learning::NetworkConfig network;
        OfflinePredictionSummary summary;
        if (learning::isReconstructionModel(options.model))
        {
            autoencoder = learning::ReconstructionModel::load(options.model, inference);
            network = autoencoder->config();
            summary.method = learning::toString(learning::TrainingMethod::SchmidAutoencoder);
        }
        else
        {
            features = learning::TraversabilityModel::load(options.model, inference);
            network = features->config();
            const std::string bank_file = (fs::path(options.model) / "prototypes.json").string();
            if (!fs::is_regular_file(bank_file))
                throw InputError(bank_file + ": missing (a feature model needs the training set's prototypes; "
                                             "`trav train` writes them)");
            bank = online::PrototypeBank::load(bank_file);
            if (bank->dimension() != network.feature_dim)
                throw InputError(bank_file + ": prototypes of dimension " + std::to_string(bank->dimension()) +
                                 ", the model's features have " + std::to_string(network.feature_dim));
            summary.method = trainedMethod(options.model) + "-offline";
        }
        if (!options.method.empty())
            summary.method = options.method;

        // The geometry layout holds the observed flag (channel 7) whatever the model reads.
        learning::NetworkConfig read = network;
        read.channels = learning::InputChannels::RgbAndGeometry;
        const learning::BevDataset dataset({options.data}, read);
        constexpr int kObservedChannel = 7;

        requireEmptyOrAbsent(options.out);
        std::error_code error;
        fs::create_directories(fs::path(options.out) / "traversability", error);
        if (error)
            throw InputError(options.out + ": cannot create the output folder: " + error.message());

        const online::SimilarityMapping mapping = similarityMappingFor(options.model, options.similarity_mapping);
        double total_ms = 0.0;
        for (std::size_t index = 0; index < dataset.size(); ++index)
        {
            const learning::BevSample sample = dataset.load(index);
            const at::Tensor input = network.channels == learning::InputChannels::Rgb ? sample.input.slice(0, 0, 3)
                                                                                        : sample.input;
            const auto started = std::chrono::steady_clock::now();
            at::Tensor traversability;
            if (autoencoder)
                traversability = autoencoder->traversability(input);
            else
            {
                const at::Tensor f = features->features(input);  // [D, H, W]
                const at::Tensor similarity =
                    bank->similarity(f.reshape({f.size(0), -1}).t()).reshape({f.size(1), f.size(2)});
                traversability = similarity.to(at::kCPU, at::kFloat).contiguous();
                float *values = traversability.data_ptr<float>();
                for (int64_t i = 0; i < traversability.numel(); ++i)
                    values[i] = mapping(values[i]);
            }
            total_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
            cv::Mat observed;
            toMat(sample.input[kObservedChannel]).convertTo(observed, CV_8U, 255.0);
            const learning::BevFrame &frame = dataset.frame(index);
            eval::writeTraversabilityPng((fs::path(options.out) / "traversability" / (frame.stem + ".png")).string(),
                                         toMat(traversability), observed);
            if (progress)
                progress(index + 1, dataset.size());
        }
        summary.frames = dataset.size();
        summary.ms_per_frame = summary.frames > 0 ? total_ms / static_cast<double>(summary.frames) : 0.0;
        const nlohmann::json run = {{"format", "trav-predict/1"},  {"method", summary.method},
                                    {"model", options.model},      {"data", options.data},
                                    {"frames", summary.frames},    {"ms_per_frame", summary.ms_per_frame},
                                    {"device", options.device}};
        io::writeTextFileAtomically((fs::path(options.out) / "run.json").string(), run.dump(2) + "\n");
        return summary;
    }
}  // namespace trav::app
