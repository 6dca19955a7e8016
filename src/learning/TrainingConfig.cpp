#include "trav/learning/TrainingConfig.h"

#include "../common/YamlFields.h"
#include "../common/YamlFile.h"

#include "trav/core/Error.h"
#include "trav/core/InputLimits.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <sstream>

namespace trav::learning
{
    namespace
    {
        template <typename T>
        std::string problem(const std::string &field, const char *requirement, T value)
        {
            std::ostringstream text;
            text << field << ": must be " << requirement << ", got " << value;
            return text.str();
        }

        bool in(double v, double lo, double hi)
        {
            return std::isfinite(v) && v >= lo && v <= hi;
        }
    }  // namespace

    std::string LossConfig::validate() const
    {
        if (!in(tau, 1e-4, 100.0))
            return problem("loss.tau", "in [1e-4, 100]", tau);
        if (!in(sigma, 0.0, 10.0) || sigma <= 0.0)
            return problem("loss.sigma", "in (0, 10]", sigma);
        if (negative_prototypes < 1)
            return problem("loss.negative_prototypes", ">= 1", negative_prototypes);
        if (cluster_counts.empty())
            return "loss.cluster_counts: must hold at least one k";
        for (int k : cluster_counts)
            if (k < 1 || k > 100000)
                return problem("loss.cluster_counts", "in [1, 100000] each", k);
        if (min_samples_per_prototype < 1)
            return problem("loss.min_samples_per_prototype", ">= 1", min_samples_per_prototype);
        if (queue_capacity < 1 || queue_capacity > 10000000)
            return problem("loss.queue_capacity", "in [1, 1e7]", queue_capacity);
        if (kmeans_iterations < 1 || kmeans_iterations > 10000)
            return problem("loss.kmeans_iterations", "in [1, 10000]", kmeans_iterations);
        if (recluster_every_steps < 1)
            return problem("loss.recluster_every_steps", ">= 1", recluster_every_steps);
        if (pixels_per_class < 2 || pixels_per_class > 1000000)
            return problem("loss.pixels_per_class", "in [2, 1e6]", pixels_per_class);
        if (warmup_epochs < 0)
            return problem("loss.warmup_epochs", ">= 0", warmup_epochs);
        if (!(colour_invariance >= 0.0 && colour_invariance <= 100.0))
            return problem("loss.colour_invariance", "in [0, 100]", colour_invariance);
        if (!use_contrast && !use_cluster && !use_unlabel)
            return "loss.use_contrast, use_cluster, use_unlabel: at least one loss term must be on";
        return "";
    }

    const char *toString(TrainingMethod method)
    {
        switch (method)
        {
        case TrainingMethod::Trav:
            return "trav";
        case TrainingMethod::SchmidAutoencoder:
            return "schmid-autoencoder";
        case TrainingMethod::JungMaskContrast:
            return "jung-mask-contrast";
        }
        return "trav";
    }

    TrainingMethod parseTrainingMethod(const std::string &text, const std::string &what)
    {
        for (TrainingMethod method :
             {TrainingMethod::Trav, TrainingMethod::SchmidAutoencoder, TrainingMethod::JungMaskContrast})
            if (text == toString(method))
                return method;
        throw InputError(what + ": unknown method '" + text + "' (one of: trav, schmid-autoencoder, jung-mask-contrast)");
    }

    std::string BaselineConfig::validate() const
    {
        if (!in(region_size, 1e-3, 1e3))
            return problem("baseline.region_size", "in [0.001, 1000] m", region_size);
        if (!in(region_ruler, 1e-3, 1e4))
            return problem("baseline.region_ruler", "in [0.001, 10000]", region_ruler);
        if (region_iterations < 1 || region_iterations > 1000)
            return problem("baseline.region_iterations", "in [1, 1000]", region_iterations);
        if (error_samples_per_frame < 1 || error_samples_per_frame > 1000000)
            return problem("baseline.error_samples_per_frame", "in [1, 1e6]", error_samples_per_frame);
        return "";
    }

    std::string AugmentationConfig::validate() const
    {
        if (!in(brightness, 0.0, 0.999))
            return problem("augmentation.brightness", "in [0, 1)", brightness);
        if (!in(contrast, 0.0, 0.999))
            return problem("augmentation.contrast", "in [0, 1)", contrast);
        if (!in(colour_dropout, 0.0, 1.0))
            return problem("augmentation.colour_dropout", "in [0, 1]", colour_dropout);
        return "";
    }

    std::string TrainingConfig::validate() const
    {
        if (std::string p = network.validate(); !p.empty())
            return "network." + p;
        if (std::string p = loss.validate(); !p.empty())
            return p;
        if (std::string p = augmentation.validate(); !p.empty())
            return p;
        if (std::string p = baseline.validate(); !p.empty())
            return p;
        if (method == TrainingMethod::JungMaskContrast && (loss.use_cluster || loss.use_unlabel || !loss.use_contrast))
            return "loss.use_contrast / use_cluster / use_unlabel: method jung-mask-contrast trains L_contrast only "
                   "(set use_contrast: true, use_cluster: false, use_unlabel: false)";
        if (loss.colour_invariance > 0.0 && (method != TrainingMethod::Trav || network.channels != InputChannels::RgbAndGeometry))
            return "loss.colour_invariance: needs network.input_channels rgb+geometry and training.method trav (it is " +
                   toString(network.channels) + ", " + toString(method) + ")";
        if (epochs < 1 || epochs > 100000)
            return problem("training.epochs", "in [1, 100000]", epochs);
        if (batch_size < 1 || batch_size > 4096)
            return problem("training.batch_size", "in [1, 4096]", batch_size);
        if (!in(learning_rate, 0.0, 10.0) || learning_rate <= 0.0)
            return problem("training.learning_rate", "in (0, 10]", learning_rate);
        if (!in(poly_power, 0.0, 100.0))
            return problem("training.poly_power", "in [0, 100]", poly_power);
        if (!in(weight_decay, 0.0, 10.0))
            return problem("training.weight_decay", "in [0, 10]", weight_decay);
        if (!(train_fraction > 0.0 && train_fraction < 1.0))
            return problem("training.train_fraction", "in (0, 1)", train_fraction);
        if (!in(validation_fraction, 0.0, 0.9))
            return problem("training.validation_fraction", "in [0, 0.9]", validation_fraction);
        if (validation_max_frames < 1 || validation_max_frames > 100000)
            return problem("training.validation_max_frames", "in [1, 100000]", validation_max_frames);
        if (early_stopping_patience < 0 || early_stopping_patience > 100000)
            return problem("training.early_stopping_patience", "in [0, 100000]", early_stopping_patience);
        if (early_stopping_patience > 0 && validation_fraction <= 0.0)
            return "training.early_stopping_patience: early stopping needs validation frames (set training.validation_fraction > 0)";
        if (max_steps_per_epoch < 0)
            return problem("training.max_steps_per_epoch", ">= 0", max_steps_per_epoch);
        if (checkpoint_every_epochs < 1)
            return problem("training.checkpoint_every_epochs", ">= 1", checkpoint_every_epochs);
        if (threads < 0 || threads > 1024)
            return problem("training.threads", "in [0, 1024]", threads);
        return "";
    }

    TrainingConfig loadTrainingConfig(const std::string &path)
    {
        // Sections are optional (absent: the defaults); every field a section gives must be one it reads.
        const yaml_file::YamlFields document(yaml_file::load(path, path + " (training config)"), path);
        document.rejectUnknownKeys({"network", "loss", "augmentation", "baseline", "training"});
        TrainingConfig c;
        {
            const yaml_file::YamlFields s = document.optionalMapping("network");
            std::string backbone = toString(c.network.backbone), channels = toString(c.network.channels);
            s.read("backbone", backbone);
            s.read("input_channels", channels);
            c.network.backbone = parseBackbone(backbone, path + ": network.backbone");
            c.network.channels = parseInputChannels(channels, path + ": network.input_channels");
            s.read("feature_dim", c.network.feature_dim);
            s.read("base_width", c.network.base_width);
            s.read("bev_rows", c.network.bev_rows);
            s.read("bev_cols", c.network.bev_cols);
            s.read("resolution", c.network.resolution);
            s.rejectUnread();
        }
        {
            const yaml_file::YamlFields s = document.optionalMapping("loss");
            s.read("tau", c.loss.tau);
            s.read("sigma", c.loss.sigma);
            s.read("negative_prototypes", c.loss.negative_prototypes);
            s.read("cluster_counts", c.loss.cluster_counts);
            s.read("min_samples_per_prototype", c.loss.min_samples_per_prototype);
            s.read("queue_capacity", c.loss.queue_capacity);
            s.read("kmeans_iterations", c.loss.kmeans_iterations);
            s.read("recluster_every_steps", c.loss.recluster_every_steps);
            s.read("pixels_per_class", c.loss.pixels_per_class);
            s.read("warmup_epochs", c.loss.warmup_epochs);
            s.read("use_contrast", c.loss.use_contrast);
            s.read("use_cluster", c.loss.use_cluster);
            s.read("use_unlabel", c.loss.use_unlabel);
            s.read("colour_invariance", c.loss.colour_invariance);
            s.rejectUnread();
        }
        {
            const yaml_file::YamlFields s = document.optionalMapping("augmentation");
            s.read("flips", c.augmentation.flips);
            s.read("rotations", c.augmentation.rotations);
            s.read("brightness", c.augmentation.brightness);
            s.read("contrast", c.augmentation.contrast);
            s.read("colour_dropout", c.augmentation.colour_dropout);
            s.rejectUnread();
        }
        {
            const yaml_file::YamlFields s = document.optionalMapping("baseline");
            s.read("region_size", c.baseline.region_size);
            s.read("region_ruler", c.baseline.region_ruler);
            s.read("region_iterations", c.baseline.region_iterations);
            s.read("error_samples_per_frame", c.baseline.error_samples_per_frame);
            s.rejectUnread();
        }
        {
            const yaml_file::YamlFields s = document.optionalMapping("training");
            std::string method = toString(c.method);
            s.read("method", method);
            c.method = parseTrainingMethod(method, path + ": training.method");
            s.read("epochs", c.epochs);
            s.read("batch_size", c.batch_size);
            s.read("learning_rate", c.learning_rate);
            s.read("poly_power", c.poly_power);
            s.read("weight_decay", c.weight_decay);
            s.read("train_fraction", c.train_fraction);
            s.read("validation_fraction", c.validation_fraction);
            s.read("validation_max_frames", c.validation_max_frames);
            s.read("early_stopping_patience", c.early_stopping_patience);
            s.read("seed", c.seed);
            s.read("max_steps_per_epoch", c.max_steps_per_epoch);
            s.read("checkpoint_every_epochs", c.checkpoint_every_epochs);
            s.read("threads", c.threads);
            s.rejectUnread();
        }
        throwIfInvalid(c, path);
        return c;
    }

    std::string toYaml(const TrainingConfig &c)
    {
        YAML::Emitter y;
        y.SetDoublePrecision(15);
        y << YAML::BeginMap;
        y << YAML::Key << "network" << YAML::Value << YAML::BeginMap;
        y << YAML::Key << "backbone" << YAML::Value << toString(c.network.backbone);
        y << YAML::Key << "input_channels" << YAML::Value << toString(c.network.channels);
        y << YAML::Key << "feature_dim" << YAML::Value << c.network.feature_dim;
        y << YAML::Key << "base_width" << YAML::Value << c.network.base_width;
        y << YAML::Key << "bev_rows" << YAML::Value << c.network.bev_rows;
        y << YAML::Key << "bev_cols" << YAML::Value << c.network.bev_cols;
        y << YAML::Key << "resolution" << YAML::Value << c.network.resolution;
        y << YAML::EndMap;
        y << YAML::Key << "loss" << YAML::Value << YAML::BeginMap;
        y << YAML::Key << "tau" << YAML::Value << c.loss.tau;
        y << YAML::Key << "sigma" << YAML::Value << c.loss.sigma;
        y << YAML::Key << "negative_prototypes" << YAML::Value << c.loss.negative_prototypes;
        y << YAML::Key << "cluster_counts" << YAML::Value << YAML::Flow << c.loss.cluster_counts;
        y << YAML::Key << "min_samples_per_prototype" << YAML::Value << c.loss.min_samples_per_prototype;
        y << YAML::Key << "queue_capacity" << YAML::Value << c.loss.queue_capacity;
        y << YAML::Key << "kmeans_iterations" << YAML::Value << c.loss.kmeans_iterations;
        y << YAML::Key << "recluster_every_steps" << YAML::Value << c.loss.recluster_every_steps;
        y << YAML::Key << "pixels_per_class" << YAML::Value << c.loss.pixels_per_class;
        y << YAML::Key << "warmup_epochs" << YAML::Value << c.loss.warmup_epochs;
        y << YAML::Key << "use_contrast" << YAML::Value << c.loss.use_contrast;
        y << YAML::Key << "use_cluster" << YAML::Value << c.loss.use_cluster;
        y << YAML::Key << "use_unlabel" << YAML::Value << c.loss.use_unlabel;
        y << YAML::Key << "colour_invariance" << YAML::Value << c.loss.colour_invariance;
        y << YAML::EndMap;
        y << YAML::Key << "augmentation" << YAML::Value << YAML::BeginMap;
        y << YAML::Key << "flips" << YAML::Value << c.augmentation.flips;
        y << YAML::Key << "rotations" << YAML::Value << c.augmentation.rotations;
        y << YAML::Key << "brightness" << YAML::Value << c.augmentation.brightness;
        y << YAML::Key << "contrast" << YAML::Value << c.augmentation.contrast;
        y << YAML::Key << "colour_dropout" << YAML::Value << c.augmentation.colour_dropout;
        y << YAML::EndMap;
        y << YAML::Key << "baseline" << YAML::Value << YAML::BeginMap;
        y << YAML::Key << "region_size" << YAML::Value << c.baseline.region_size;
        y << YAML::Key << "region_ruler" << YAML::Value << c.baseline.region_ruler;
        y << YAML::Key << "region_iterations" << YAML::Value << c.baseline.region_iterations;
        y << YAML::Key << "error_samples_per_frame" << YAML::Value << c.baseline.error_samples_per_frame;
        y << YAML::EndMap;
        y << YAML::Key << "training" << YAML::Value << YAML::BeginMap;
        y << YAML::Key << "method" << YAML::Value << toString(c.method);
        y << YAML::Key << "epochs" << YAML::Value << c.epochs;
        y << YAML::Key << "batch_size" << YAML::Value << c.batch_size;
        y << YAML::Key << "learning_rate" << YAML::Value << c.learning_rate;
        y << YAML::Key << "poly_power" << YAML::Value << c.poly_power;
        y << YAML::Key << "weight_decay" << YAML::Value << c.weight_decay;
        y << YAML::Key << "train_fraction" << YAML::Value << c.train_fraction;
        y << YAML::Key << "validation_fraction" << YAML::Value << c.validation_fraction;
        y << YAML::Key << "validation_max_frames" << YAML::Value << c.validation_max_frames;
        y << YAML::Key << "early_stopping_patience" << YAML::Value << c.early_stopping_patience;
        y << YAML::Key << "seed" << YAML::Value << c.seed;
        y << YAML::Key << "max_steps_per_epoch" << YAML::Value << c.max_steps_per_epoch;
        y << YAML::Key << "checkpoint_every_epochs" << YAML::Value << c.checkpoint_every_epochs;
        y << YAML::Key << "threads" << YAML::Value << c.threads;
        y << YAML::EndMap;
        y << YAML::EndMap;
        return std::string(y.c_str()) + "\n";
    }
}  // namespace trav::learning
