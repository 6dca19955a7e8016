#include "Reproduction.h"

#include "CliSupport.h"

#include "LiveRun.h"
#include "MapRendering.h"
#include "OfflinePrediction.h"
#include "ResultsConfig.h"

#include "trav/core/Error.h"
#include "trav/dataset/BevDataset.h"
#include "trav/drive/Drive.h"
#include "trav/eval/DriveEvaluation.h"
#include "trav/eval/EvaluationReport.h"
#include "trav/io/AtomicFile.h"
#include "trav/io/ImageFile.h"
#include "trav/io/StagedFolder.h"
#include "trav/learning/Trainer.h"
#include "trav/learning/TrainingConfig.h"
#include "trav/online/TrainingPrototypes.h"
#include "trav/sim/Simulation.h"

#include <nlohmann/json.hpp>
#include <ompl/config.h>
#include <opencv2/core/version.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <torch/version.h>

#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <sstream>

namespace trav::app
{
    namespace fs = std::filesystem;

    namespace
    {
        using learning::TrainingMethod;

        constexpr const char *kSchmid = "Schmid et al. 2022 (autoencoder)";
        constexpr const char *kJung = "Jung et al. 2024 (V-STRONG, SLIC masks)";
        constexpr const char *kOurs = "ours (adaptive, LiDAR override)";
        constexpr const char *kOursNetwork = "ours (adaptive, network only)";

        /// The sizes of a run: `quick` fits in CI, the full one in about an hour on the 2-core CPU.
        struct Scale
        {
            int train_frames = 100;
            int test_frames = 60;
            double lidar_rate_hz = sim::SimulationOptions{}.lidar_rate_hz;
            learning::TrainingConfig config;
            std::string config_source;  ///< where the training config came from, for the report
        };

        /// The config one method trains with: the network, data and schedule of `base`, the method's own losses.
        /// loss.colour_invariance is a term of ours (LossConfig), not of the baselines' methods.
        learning::TrainingConfig methodConfig(const learning::TrainingConfig &base, TrainingMethod method)
        {
            learning::TrainingConfig c = base;
            c.method = method;
            if (method != TrainingMethod::Trav)
                c.loss.colour_invariance = 0.0;
            if (method == TrainingMethod::JungMaskContrast)
            {
                c.loss.use_contrast = true;
                c.loss.use_cluster = false;
                c.loss.use_unlabel = false;
            }
            return c;
        }

        /// Every config the run will train with, checked before the first step (not ten minutes in).
        void validateMethodConfigs(const learning::TrainingConfig &base, const std::string &source)
        {
            for (const TrainingMethod method :
                 {TrainingMethod::Trav, TrainingMethod::SchmidAutoencoder, TrainingMethod::JungMaskContrast})
                if (std::string problem = methodConfig(base, method).validate(); !problem.empty())
                    throw InputError("trav reproduce: " + source + " as " + learning::toString(method) +
                                     " trains it: " + problem);
        }

        /// The full run: `trav simulate`'s sensors (10 Hz, 64 beams) and the results config (configs/cpu.yaml
        /// or `config_file`); `configs_dir`/results.yaml holds it as used (train_fraction 0.9).
        Scale fullScale(const std::string &config_file, const fs::path &configs_dir)
        {
            Scale scale;
            fs::create_directories(configs_dir);
            const fs::path copy = configs_dir / "results.yaml";
            if (config_file.empty())
                io::writeTextFileAtomically(copy.string(), kResultsConfigYaml);
            scale.config = learning::loadTrainingConfig(config_file.empty() ? copy.string() : config_file);
            scale.config_source = config_file.empty() ? std::string(kResultsConfigSource) + " (built in)" : config_file;
            scale.config.train_fraction = 0.9;  // the test drives are other worlds: nearly every training frame trains
            if (std::string problem = scale.config.validate(); !problem.empty())
                throw InputError("trav reproduce: " + scale.config_source + ": " + problem);
            validateMethodConfigs(scale.config, scale.config_source);
            io::writeTextFileAtomically(copy.string(), learning::toYaml(scale.config));  // what every training used
            return scale;
        }

        /// --quick: tiny drives at 2 Hz (~2.5 m between sweeps, so few frames cover a route) and a tiny network.
        Scale quickScale()
        {
            Scale scale;
            learning::TrainingConfig &c = scale.config;
            c.network.backbone = learning::Backbone::ResNet18;
            c.network.channels = learning::InputChannels::RgbAndGeometry;
            c.network.feature_dim = 8;
            c.network.base_width = 4;
            c.loss.negative_prototypes = 8;
            c.loss.cluster_counts = {4, 8};
            c.loss.queue_capacity = 512;
            c.loss.kmeans_iterations = 10;
            c.loss.recluster_every_steps = 2;
            c.loss.pixels_per_class = 64;
            c.loss.warmup_epochs = 1;
            c.epochs = 2;
            c.batch_size = 2;
            c.learning_rate = 2e-3;
            c.max_steps_per_epoch = 4;
            c.loss.colour_invariance = 1.0;  // as configs/cpu.yaml: the same code path as the full run
            c.train_fraction = 0.9;  // the test drives are other worlds: nearly every training frame trains
            c.seed = 1;
            validateMethodConfigs(c, "the built-in tiny config of --quick");
            scale.train_frames = 10;
            scale.test_frames = 6;
            scale.lidar_rate_hz = 2.0;
            scale.config_source = "the built-in tiny config of --quick";
            return scale;
        }

        /// The output folder, the commands that reproduce each step, and the rows.
        class Reproduction
        {
        public:
            /// \param root where the files go (a staging folder); options.out is the name the report shows.
            Reproduction(const ReproductionOptions &options, const ReproductionProgress &progress, fs::path root)
                : options_(options), progress_(progress), root_(std::move(root)),
                  scale_(options.quick ? quickScale() : fullScale(options.config, root_ / "configs"))
            {
            }

            ReproductionSummary run();

        private:
            void step(const std::string &what)
            {
                ++step_;
                if (progress_)
                    progress_(step_, steps_, what);
            }
            fs::path drive(sim::Scenario scenario, const char *part) const
            {
                return root_ / "drives" / (std::string(sim::toString(scenario)) + "-" + part);
            }
            fs::path bev(sim::Scenario scenario, const char *part) const
            {
                return root_ / "bev" / (std::string(sim::toString(scenario)) + "-" + part);
            }
            void simulate(sim::Scenario scenario, unsigned seed, int frames, const fs::path &folder);
            void buildBev(const fs::path &drive_folder, const fs::path &out);
            fs::path train(const learning::TrainingConfig &config, const std::vector<fs::path> &data,
                           const std::string &name);
            fs::path runOurs(const fs::path &drive_folder, const fs::path &model, const std::string &name,
                             online::PrototypeMode mode, bool obstacle_override);
            fs::path predict(const fs::path &data, const fs::path &model, const std::string &name);
            void score(const std::string &table, sim::Scenario scenario, const std::string &method,
                       const fs::path &drive_folder, const fs::path &prediction);
            void writeFigure();
            void writeReport(double seconds, bool complete);

            ReproductionOptions options_;
            ReproductionProgress progress_;
            fs::path root_;  ///< the staging folder the run writes in (renamed onto options_.out at the end)

            /// \brief `path` as it will be once the run is committed (under options_.out, not the staging folder):
            /// what report.md's commands show, so that each can be run again.
            std::string shown(const fs::path &path) const
            {
                const fs::path relative = path.lexically_relative(root_);
                if (relative.empty() || *relative.begin() == "..")
                    return path.string();
                return (fs::path(options_.out) / relative).string();
            }
            Scale scale_;
            int step_ = 0;
            int steps_ = 0;
            std::vector<std::string> commands_;
            std::vector<ReproductionRow> rows_;
            std::vector<std::pair<sim::Scenario, std::vector<fs::path>>> figure_;  ///< per scenario: Schmid, Jung, ours
            std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
        };

        void Reproduction::simulate(sim::Scenario scenario, unsigned seed, int frames, const fs::path &folder)
        {
            step("simulate " + std::string(sim::toString(scenario)) + " seed " + std::to_string(seed));
            sim::SimulationOptions o;
            o.scenario = scenario;
            o.seed = seed;
            o.frames = frames;
            o.lidar_rate_hz = scale_.lidar_rate_hz;
            sim::simulateDrive(o, folder.string());
            io::markComplete(folder.string());
            std::ostringstream command;
            command << "trav simulate --scenario " << sim::toString(scenario) << " --seed " << seed << " --frames "
                    << frames << " --lidar-rate " << scale_.lidar_rate_hz << " --out " << shown(folder);
            commands_.push_back(command.str());
        }

        void Reproduction::buildBev(const fs::path &drive_folder, const fs::path &out)
        {
            step("BEV + labels of " + drive_folder.filename().string());
            dataset::buildDataset(drive::Drive::open(drive_folder.string()), out.string());
            io::markComplete(out.string());
            commands_.push_back("trav bev --drive " + shown(drive_folder) + " --out " + shown(out));
        }

        fs::path Reproduction::train(const learning::TrainingConfig &config, const std::vector<fs::path> &data,
                                     const std::string &name)
        {
            step("train " + name + " (" + learning::toString(config.method) + ")");
            const fs::path config_file = root_ / "configs" / (name + ".yaml");
            fs::create_directories(config_file.parent_path());
            io::writeTextFileAtomically(config_file.string(), learning::toYaml(config));
            const fs::path out = root_ / "models" / name;
            fs::create_directories(out);
            std::vector<std::string> folders;
            std::string data_flags;
            for (const fs::path &folder : data)
            {
                folders.push_back(folder.string());
                data_flags += " --data " + shown(folder);
            }
            learning::Trainer trainer(config, folders, out.string(), options_.device);
            const learning::TrainingResult result = trainer.run(false);
            if (result.diverged)
                throw InputError("trav reproduce: training " + name + " diverged: " + result.message);
            if (config.method != TrainingMethod::SchmidAutoencoder)
            {
                online::TrainingPrototypeOptions prototypes;
                prototypes.train_fraction = config.train_fraction;
                prototypes.seed = config.seed;
                if (config.method == TrainingMethod::JungMaskContrast)
                    prototypes.prototypes = 1;  // V-STRONG: the mean trajectory feature
                online::saveTrainingSetPrototypes(online::trainingPrototypes(out.string(), folders, prototypes),
                                                  out.string());
            }
            io::markComplete(out.string());
            commands_.push_back("trav train" + data_flags + " --config " + shown(config_file) + " --out " + shown(out));
            return out;
        }

        fs::path Reproduction::runOurs(const fs::path &drive_folder, const fs::path &model, const std::string &name,
                                       online::PrototypeMode mode, bool obstacle_override)
        {
            step("trav run " + name);
            LiveRunOptions o;
            o.drive = drive_folder.string();
            o.model = model.string();
            o.out = (root_ / "runs" / name).string();
            o.device = options_.device;
            if (options_.threads > 0)
                o.threads = options_.threads;
            o.prototypes.mode = mode;
            // Section III-D: the adaptive queue opens its first prototype from the first wheel sample of the drive
            // (a queue that starts from the training set's K-means centres holds nearly every sample within alpha
            // already, so adaptive would equal fixed); fixed uses the training set's bank.
            if (mode == online::PrototypeMode::Fixed)
                o.bank = (model / "prototypes.json").string();
            o.layer.obstacle_override = obstacle_override;
            o.method = name;
            runLiveDrive(o);
            io::markComplete(o.out);
            commands_.push_back("trav run --drive " + shown(o.drive) + " --model " + shown(o.model) + " --prototypes " +
                                online::toString(mode) + (o.bank.empty() ? "" : " --bank " + shown(o.bank)) +
                                (obstacle_override ? "" : " --no-obstacle-override") + " --out " + shown(o.out));
            return o.out;
        }

        fs::path Reproduction::predict(const fs::path &data, const fs::path &model, const std::string &name)
        {
            step("trav predict " + name);
            OfflinePredictionOptions o;
            o.data = data.string();
            o.model = model.string();
            o.out = (root_ / "runs" / name).string();
            o.device = options_.device;
            o.threads = options_.threads;
            o.method = name;
            predictOffline(o);
            io::markComplete(o.out);
            commands_.push_back("trav predict --data " + shown(o.data) + " --model " + shown(o.model) + " --out " +
                                shown(o.out));
            return o.out;
        }

        void Reproduction::score(const std::string &table, sim::Scenario scenario, const std::string &method,
                                 const fs::path &drive_folder, const fs::path &prediction)
        {
            eval::DriveScoringOptions scoring;
            scoring.method = method;
            const eval::DriveEvaluation evaluation = eval::scoreDrive(drive_folder.string(), prediction.string(), scoring);
            eval::writeEvaluation(evaluation, (prediction / "eval").string());
            commands_.push_back("trav eval --drive " + shown(drive_folder) + " --pred " + shown(prediction));
            const eval::BinaryMetrics &m = evaluation.metrics;
            ReproductionRow row;
            row.table = table;
            row.scenario = sim::toString(scenario);
            row.method = method;
            row.auroc = m.auroc;
            row.ap = m.average_precision;
            row.f1 = m.best_f1.f1;
            row.precision = m.best_f1.precision;
            row.recall = m.best_f1.recall;
            row.fpr = m.best_f1.fpr;
            row.fnr = m.best_f1.fnr;
            row.coverage = evaluation.coverage;
            row.prediction = fs::relative(prediction, root_).string();
            rows_.push_back(row);
            // The report so far: a long run that stops early still leaves its finished rows.
            writeReport(std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count(), false);
        }

        ReproductionSummary Reproduction::run()
        {
            started_ = std::chrono::steady_clock::now();
            const auto has = [&](sim::Scenario s) {
                return std::find(options_.scenarios.begin(), options_.scenarios.end(), s) != options_.scenarios.end();
            };
            const bool ablations =
                options_.ablations && has(sim::Scenario::OffroadSummer) && has(sim::Scenario::OffroadWinter);
            const int n = static_cast<int>(options_.scenarios.size());
            // Per scenario: 2 drives, 2 BEV folders, 2 predictions, 2 runs; 3 trainings on all scenarios' training
            // drives; ablations: 5 trainings, 6 runs.
            steps_ = n * 8 + 3 + (ablations ? 11 : 0);

            const learning::TrainingConfig &base = scale_.config;
            std::vector<fs::path> training_bevs;
            for (const sim::Scenario scenario : options_.scenarios)
            {
                simulate(scenario, options_.train_seed, scale_.train_frames, drive(scenario, "train"));
                simulate(scenario, options_.test_seed, scale_.test_frames, drive(scenario, "test"));
                buildBev(drive(scenario, "train"), bev(scenario, "train"));
                buildBev(drive(scenario, "test"), bev(scenario, "test"));
                training_bevs.push_back(bev(scenario, "train"));
            }
            // Table I: each method trains once on the training drives of every scenario (as a user trains on all
            // the drives they have), the same frames, config and step budget for all three, and is tested on each
            // scenario's test world (another seed: never trained or tuned on).
            const fs::path ours = train(methodConfig(base, TrainingMethod::Trav), training_bevs, "ours");
            const fs::path schmid =
                train(methodConfig(base, TrainingMethod::SchmidAutoencoder), training_bevs, "schmid");
            const fs::path jung = train(methodConfig(base, TrainingMethod::JungMaskContrast), training_bevs, "jung");
            for (const sim::Scenario scenario : options_.scenarios)
            {
                const std::string name = sim::toString(scenario);
                const fs::path test_drive = drive(scenario, "test");
                const fs::path p_schmid = predict(bev(scenario, "test"), schmid, name + "-schmid");
                const fs::path p_jung = predict(bev(scenario, "test"), jung, name + "-jung");
                const fs::path p_ours = runOurs(test_drive, ours, name + "-ours", online::PrototypeMode::Adaptive, true);
                const fs::path p_network =
                    runOurs(test_drive, ours, name + "-ours-network", online::PrototypeMode::Adaptive, false);
                score("I", scenario, kSchmid, test_drive, p_schmid);
                score("I", scenario, kJung, test_drive, p_jung);
                score("I", scenario, kOursNetwork, test_drive, p_network);
                score("I", scenario, kOurs, test_drive, p_ours);
                figure_.push_back({scenario, {bev(scenario, "test"), p_schmid, p_jung, p_ours}});
            }

            if (ablations)
            {
                // Table II: trained on offroad-summer, tested on offroad-winter.
                const fs::path winter = drive(sim::Scenario::OffroadWinter, "test");
                struct Terms
                {
                    const char *name;
                    bool l1, l2, l3;
                };
                for (const Terms &terms : {Terms{"L1", true, false, false}, Terms{"L1+L2", true, true, false},
                                           Terms{"L1+L3", true, false, true}, Terms{"L2+L3", false, true, true}})
                {
                    learning::TrainingConfig c = methodConfig(base, TrainingMethod::Trav);
                    c.loss.use_contrast = terms.l1;
                    c.loss.use_cluster = terms.l2;
                    c.loss.use_unlabel = terms.l3;
                    std::string id = std::string("ablation-") + terms.name;
                    std::replace(id.begin(), id.end(), '+', '_');
                    const fs::path model = train(c, {bev(sim::Scenario::OffroadSummer, "train")}, id);
                    const fs::path run = runOurs(winter, model, id, online::PrototypeMode::Adaptive, false);
                    score("II", sim::Scenario::OffroadWinter, terms.name, winter, run);
                }
                const fs::path summer_ours =
                    train(methodConfig(base, TrainingMethod::Trav), {bev(sim::Scenario::OffroadSummer, "train")},
                          "ablation-L1_L2_L3");
                const fs::path fixed =
                    runOurs(winter, summer_ours, "ablation-L1_L2_L3-fixed", online::PrototypeMode::Fixed, false);
                const fs::path adaptive =
                    runOurs(winter, summer_ours, "ablation-L1_L2_L3-adaptive", online::PrototypeMode::Adaptive, false);
                score("II", sim::Scenario::OffroadWinter, "L1+L2+L3, fixed prototypes", winter, fixed);
                score("II", sim::Scenario::OffroadWinter, "L1+L2+L3, adaptive prototypes", winter, adaptive);
            }
            writeFigure();
            const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
            writeReport(seconds, true);
            return ReproductionSummary{rows_, seconds};
        }

        void Reproduction::writeFigure()
        {
            constexpr int kEdge = 200;
            std::vector<cv::Mat> rows;
            for (const auto &[scenario, folders] : figure_)
            {
                const fs::path test_drive = drive(scenario, "test");
                const drive::Drive d = drive::Drive::open(test_drive.string());
                const std::string stem = d.frames()[d.frames().size() / 2].stem;
                const std::string name = sim::toString(scenario);
                const auto read = [&](const fs::path &file, int flags) {
                    return io::readImage(file.string(), flags, file.string() + " (for the qualitative figure)");
                };
                std::vector<cv::Mat> tiles{
                    captionedTile(read(folders[0] / "bev_rgb" / (stem + ".png"), cv::IMREAD_COLOR), name + " BEV", kEdge),
                    captionedTile(colourGroundTruth(read(test_drive / "gt" / (stem + ".png"), cv::IMREAD_GRAYSCALE)),
                                  "ground truth", kEdge)};
                const char *captions[] = {"Schmid", "Jung (V-STRONG)", "ours"};
                for (int m = 0; m < 3; ++m)
                    tiles.push_back(captionedTile(
                        colourPrediction(read(folders[static_cast<std::size_t>(m + 1)] / "traversability" / (stem + ".png"),
                                              cv::IMREAD_GRAYSCALE)),
                        captions[m], kEdge));
                cv::Mat row;
                cv::hconcat(tiles, row);
                rows.push_back(row);
            }
            if (rows.empty())
                return;
            cv::Mat figure;
            cv::vconcat(rows, figure);
            writePngAtomically((root_ / "qualitative.png").string(), figure);
        }

        std::string number(double value)
        {
            if (!std::isfinite(value))
                return "n/a";
            std::ostringstream text;
            text << std::fixed << std::setprecision(3) << value;
            return text.str();
        }

        /// Markdown rows of one block, the best value per column in bold (lowest for FPR / FNR).
        void writeBlock(std::ostringstream &md, const std::vector<const ReproductionRow *> &block, bool with_scenario)
        {
            const auto values = [](const ReproductionRow &r) {
                return std::vector<double>{r.auroc, r.ap, r.f1, r.precision, r.recall, r.fpr, r.fnr};
            };
            std::vector<double> best(7, std::numeric_limits<double>::quiet_NaN());
            for (const ReproductionRow *r : block)
            {
                const std::vector<double> v = values(*r);
                for (std::size_t i = 0; i < v.size(); ++i)
                    if (std::isfinite(v[i]) && (!std::isfinite(best[i]) || (i >= 5 ? v[i] < best[i] : v[i] > best[i])))
                        best[i] = v[i];
            }
            for (const ReproductionRow *r : block)
            {
                md << "| ";
                if (with_scenario)
                    md << r->scenario << " | ";
                md << r->method << " |";
                const std::vector<double> v = values(*r);
                for (std::size_t i = 0; i < v.size(); ++i)
                {
                    const bool bold = std::isfinite(v[i]) && number(v[i]) == number(best[i]);
                    md << ' ' << (bold ? "**" : "") << number(v[i]) << (bold ? "**" : "") << " |";
                }
                md << ' ' << number(r->coverage) << " |\n";
            }
        }

        void Reproduction::writeReport(double seconds, bool complete)
        {
            std::ostringstream md;
            if (!complete)
                md << "**In progress (step " << step_ << " of " << steps_ << "): the rows so far.**\n\n";
            const std::time_t now = std::time(nullptr);
            char date[32];
            std::strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
            md << "# trav reproduction" << (options_.quick ? " (--quick)" : "") << "\n\n"
               << "Written by `trav reproduce" << (options_.quick ? " --quick" : "") << " --out " << options_.out
               << "` on " << date << " in " << number(seconds / 60.0) << " min. The method paper's section IV on the\n"
               << "project's simulated drives: training worlds seed " << options_.train_seed << ", test worlds seed "
               << options_.test_seed << " (never trained or tuned on); " << scale_.train_frames << " training and "
               << scale_.test_frames << " test sweeps per scenario at " << scale_.lidar_rate_hz << " Hz; every network "
               << "trained with " << scale_.config_source
               << (options_.quick ? "" : " with train_fraction 0.9 (as used: `configs/results.yaml`)") << ".\n"
               << (options_.quick ? "**--quick: tiny drives and networks; the numbers show that the pipeline runs, "
                                    "not how good the methods are.**\n"
                                  : "")
               << "\nMetrics against the test drives' ground truth (`trav eval`): AUROC, AP, and at the F1-maximising "
                  "threshold F1, precision, recall, FPR, FNR; coverage = scored / labelled cells. Best per block in bold "
                  "(lowest for FPR, FNR).\n\n";
            const char *header = " AUROC | AP | F1 | Precision | Recall | FPR | FNR | coverage |\n";
            md << "## Table I: methods x scenarios\n\nEach method trained once on the training drives of all the scenarios "
                  "below (the same frames, config and steps for the three), tested on each scenario's test world.\n\n"
                  "| Scenario | Method |"
               << header
               << "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
            for (const sim::Scenario scenario : options_.scenarios)
            {
                std::vector<const ReproductionRow *> block;
                for (const ReproductionRow &r : rows_)
                    if (r.table == "I" && r.scenario == sim::toString(scenario))
                        block.push_back(&r);
                writeBlock(md, block, true);
            }
            md << "\n- " << kOurs << ": `trav run`, the deployed pipeline (adaptive prototypes, the queue empty at the start "
                  "as in the paper; sure LiDAR obstacles of the frame override T to 0).\n- "
               << kOursNetwork << ": the same without the override (the network and the prototypes alone).\n- "
               << kSchmid << " and " << kJung
               << ": `trav predict` (offline, no override). SAM is not available here: SLIC superpixels stand in for "
                  "its masks.\n";
            std::vector<const ReproductionRow *> ablation;
            for (const ReproductionRow &r : rows_)
                if (r.table == "II")
                    ablation.push_back(&r);
            if (!ablation.empty())
            {
                md << "\n## Table II: ablations (trained on offroad-summer, tested on offroad-winter)\n\n"
                      "L1 = L_contrast (eq. 5), L2 = L_cluster (eq. 8), L3 = L_unlabel (eq. 11). Loss rows: adaptive "
                      "prototypes, no LiDAR override.\n\n| Configuration |"
                   << header << "| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
                writeBlock(md, ablation, false);
            }
            if (complete)  // the figure is drawn once every scenario has its predictions
                md << "\n## Qualitative figure\n\nPer scenario, the middle frame of its test drive: input BEV, ground "
                      "truth (green traversable, red not, grey unknown), Schmid, Jung, ours (traversability from red 0 "
                      "to green 1; black unobserved).\n\n![qualitative](qualitative.png)\n";
            md << "\n## Versions\n\n- LibTorch " << TORCH_VERSION << ", OpenCV " << CV_VERSION << ", OMPL " << OMPL_MAJOR_VERSION << '.' << OMPL_MINOR_VERSION << '.'
               << OMPL_PATCH_VERSION
               << "\n- configs: `configs/*.yaml` here (each training's, as `trav train --config` reads it)\n\n"
               << "## Commands\n\nWhat this run did, step by step, as `trav` commands:\n\n```\n";
            for (const std::string &command : commands_)
                md << command << "\n";
            md << "```\n";
            io::writeTextFileAtomically((root_ / "report.md").string(), md.str());

            nlohmann::json rows = nlohmann::json::array();
            const auto finite = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
            for (const ReproductionRow &r : rows_)
                rows.push_back({{"table", r.table},          {"scenario", r.scenario},      {"method", r.method},
                                {"auroc", finite(r.auroc)},  {"ap", finite(r.ap)},          {"f1", finite(r.f1)},
                                {"precision", finite(r.precision)}, {"recall", finite(r.recall)},
                                {"fpr", finite(r.fpr)},      {"fnr", finite(r.fnr)},        {"coverage", finite(r.coverage)},
                                {"prediction", r.prediction}});
            const nlohmann::json report = {{"format", "trav-reproduction/1"}, {"quick", options_.quick},
                                           {"complete", complete},
                                           {"train_seed", options_.train_seed}, {"test_seed", options_.test_seed},
                                           {"training_config", scale_.config_source},
                                           {"seconds", seconds},              {"rows", rows},
                                           {"commands", commands_}};
            io::writeTextFileAtomically((root_ / "report.json").string(), report.dump(2) + "\n");
        }
    }  // namespace

    std::string ReproductionOptions::validate() const
    {
        if (out.empty())
            return "out: required";
        if (scenarios.empty())
            return "scenarios: at least one";
        if (quick && !config.empty())
            return "config: --quick trains with its own tiny config; give a config to the full run only";
        if (train_seed == test_seed)
            return "test_seed: must differ from train_seed (" + std::to_string(train_seed) + "): never test on training worlds";
        if (std::string problem = threadsProblem(threads); !problem.empty())
            return problem;
        return "";
    }

    ReproductionSummary runReproduction(const ReproductionOptions &options, const ReproductionProgress &progress)
    {
        throwIfInvalid(options, "trav reproduce");
        io::StagedFolder out(options.out);
        const ReproductionProgress checked = [&](int step, int steps, const std::string &what) {
            throwIfInterrupted();  // each step is long: stop between them
            if (progress)
                progress(step, steps, what);
        };
        ReproductionSummary summary = Reproduction(options, checked, out.path()).run();
        out.commit();
        return summary;
    }
}  // namespace trav::app
