#include "LiveRun.h"

#include "CliSupport.h"

#include "MapRendering.h"
#include "PlanningJob.h"

#include "trav/core/Error.h"
#include "trav/drive/Drive.h"
#include "trav/eval/Calibration.h"
#include "trav/eval/PredictionImage.h"
#include "trav/io/AtomicFile.h"
#include "trav/io/CostmapExport.h"
#include "trav/learning/TraversabilityModel.h"
#include "trav/online/AllocatorTuning.h"
#include "trav/plugin/CostLayer.h"

#include <ATen/Parallel.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include <unistd.h>

namespace trav::app
{
    namespace
    {
        namespace fs = std::filesystem;

        void prepareOutput(const std::string &out)
        {
            requireEmptyOrAbsent(out);
            std::error_code error;
            fs::create_directories(fs::path(out) / "traversability", error);
            fs::create_directories(fs::path(out) / "cost", error);
            if (error)
                throw InputError(out + ": cannot create the output folder: " + error.message());
        }

        /// nav2 costs of the frame in the BEV layout: 0..252 from T, 254 lethal, 255 unknown.
        cv::Mat nav2Costs(const online::CostLayerFrame &frame)
        {
            cv::Mat costs(frame.known.size(), CV_8UC1, cv::Scalar(io::nav2_cost::kUnknown));
            for (int row = 0; row < costs.rows; ++row)
                for (int col = 0; col < costs.cols; ++col)
                {
                    if (frame.known.at<std::uint8_t>(row, col) == 0)
                        continue;
                    costs.at<std::uint8_t>(row, col) = frame.lethal.at<std::uint8_t>(row, col) != 0
                                                           ? io::nav2_cost::kLethal
                                                           : io::traversabilityCost(frame.traversability.at<float>(row, col));
                }
            return costs;
        }

        cv::Mat colourTraversability(const online::CostLayerFrame &frame)
        {
            cv::Mat colour(frame.known.size(), CV_8UC3, cv::Scalar(0, 0, 0));
            for (int row = 0; row < colour.rows; ++row)
                for (int col = 0; col < colour.cols; ++col)
                    if (frame.known.at<std::uint8_t>(row, col) != 0)
                    {
                        const cv::Scalar c = frame.lethal.at<std::uint8_t>(row, col) != 0
                                                 ? cv::Scalar(255, 0, 255)
                                                 : traversabilityColour(frame.traversability.at<float>(row, col));
                        colour.at<cv::Vec3b>(row, col) = cv::Vec3b(static_cast<std::uint8_t>(c[0]),
                                                                   static_cast<std::uint8_t>(c[1]),
                                                                   static_cast<std::uint8_t>(c[2]));
                    }
            return colour;
        }

        std::vector<std::size_t> evenlySpaced(std::size_t count, std::size_t rows)
        {
            rows = std::max<std::size_t>(1, std::min(rows, count));
            std::vector<std::size_t> chosen;
            for (std::size_t i = 0; i < rows && count > 0; ++i)
                chosen.push_back(rows == 1 ? count / 2 : i * (count - 1) / (rows - 1));
            return chosen;
        }

        /// The process's resident set size [MiB] from /proc/self/statm (Linux); NaN where unavailable.
        double residentSetMiB()
        {
            std::ifstream statm("/proc/self/statm");
            double total_pages = 0.0, resident_pages = 0.0;
            if (!(statm >> total_pages >> resident_pages))
                return std::numeric_limits<double>::quiet_NaN();
            return resident_pages * static_cast<double>(::sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
        }
    }  // namespace

    double percentile(std::vector<double> values, double fraction)
    {
        if (values.empty())
            return 0.0;
        std::sort(values.begin(), values.end());
        const std::size_t index = static_cast<std::size_t>(std::ceil(fraction * values.size())) - 1;
        return values[std::min(index, values.size() - 1)];
    }

    curves::Pose2D planarPose(const Eigen::Isometry3d &T)
    {
        const Eigen::Vector3d forward = T.linear().col(0);
        return {T.translation().x(), T.translation().y(), std::atan2(forward.y(), forward.x())};
    }

    online::PrototypeBank initialPrototypeBank(const std::string &model, const std::string &bank_path,
                                               const online::PrototypeBankOptions &bank_options, int dimension)
    {
        std::string path = bank_path;
        if (path.empty() && bank_options.mode == online::PrototypeMode::Fixed)
        {
            path = (fs::path(model) / "prototypes.json").string();
            if (!fs::exists(path))
                throw InputError(path + ": fixed prototypes need the training set's bank (written by trav train) "
                                        "or --bank FILE");
        }
        online::PrototypeBank bank = path.empty() ? online::PrototypeBank(dimension, bank_options)
                                                  : online::PrototypeBank::load(path, bank_options);
        if (bank.dimension() != dimension)
            throw InputError(path + ": prototypes of dimension " + std::to_string(bank.dimension()) +
                             ", the model's features have " + std::to_string(dimension));
        return bank;
    }

    plugin::PlanningOptions LiveRunOptions::defaultLivePlanning()
    {
        plugin::PlanningOptions planning;
        planning.space = plugin::SpaceType::ReedsShepp;
        planning.unknown_policy = plugin::UnknownPolicy::AllowAtCost;
        return planning;
    }

    std::string LiveRunOptions::validate() const
    {
        if (drive.empty() || model.empty() || out.empty())
            return "drive, model and out are required";
        if (preview_frames == 0)
            return "preview_frames: must be >= 1";
        if (!(plan_time > 0.0))
            return "plan_time: must be > 0 [s]";
        if (std::string problem = threadsProblem(threads); !problem.empty())
            return problem;
        if (goal && !goal->allFinite())
            return "goal: must be finite";
        if (std::string problem = layer.validate(); !problem.empty())
            return "layer." + problem;
        if (std::string problem = prototypes.validate(); !problem.empty())
            return "prototypes." + problem;
        if (std::string problem = vehicle_planning.validate(); !problem.empty())
            return problem;
        return planning.validate();
    }

    online::SimilarityMapping similarityMappingFor(const std::string &model_dir, const std::string &choice)
    {
        if (choice.empty() || choice == "linear")
            return {};
        if (choice == "model")
            return online::loadSimilarityMapping((fs::path(model_dir) / online::kSimilarityMappingFile).string());
        return online::loadSimilarityMapping(choice);
    }

    online::CostLayerOptions layerOptionsFor(const online::CostLayerOptions &layer,
                                             const learning::TraversabilityModel &model, const std::string &model_dir,
                                             const std::string &mapping_choice, const std::string &calibration)
    {
        online::CostLayerOptions options = layer;
        options.mapping = similarityMappingFor(model_dir, mapping_choice);
        options.bev.rows = model.config().bev_rows;
        options.bev.cols = model.config().bev_cols;
        options.bev.resolution = model.config().resolution;
        if (!calibration.empty())
            options.calibration = eval::loadCalibration(calibration);
        return options;
    }

    LiveRunSummary runLiveDrive(const LiveRunOptions &options, const FrameDone &progress)
    {
        throwIfInvalid(options, "trav run");
        const drive::Drive drive = drive::Drive::open(options.drive);
        drive.requireFrameFiles();  // a broken frame fails the run before any work
        const drive::VehicleGeometry &vehicle = drive.spec().vehicle;
        const plugin::PlanningOptions planning =
            options.vehicle_planning.applyTo(options.planning, vehicle, vehicle.min_turning_radius);
        if (options.goal)
            throwIfInvalid(planning, "trav run: planning for " + options.drive + "'s vehicle");
        if (options.threads > 0)
            at::set_num_threads(options.threads);
        learning::InferenceOptions inference;
        inference.device = options.device;
        learning::TraversabilityModel model = learning::TraversabilityModel::load(options.model, inference);
        const online::CostLayerOptions layer_options = layerOptionsFor(options.layer, model, options.model, options.similarity_mapping,
                                                                       options.calibration);
        online::PrototypeBank bank = initialPrototypeBank(options.model, options.bank, options.prototypes,
                                                          model.config().feature_dim);
        prepareOutput(options.out);

        plugin::CostLayer layer;
        online::TraversabilityCostLayer costs(drive.spec(), std::move(model), layer_options, std::move(bank),
                                              [&layer](std::shared_ptr<const TraversabilityMap> map, double stamp) {
                                                  layer.publish(std::move(map), stamp);
                                              });
        const std::vector<std::size_t> preview = evenlySpaced(drive.frames().size(), options.preview_frames);
        std::vector<cv::Mat> preview_rows;
        std::ostringstream plans_csv;
        plans_csv << "stem,solved,exact,cost,length_m,time_s,note\n";
        const std::vector<std::string> stages = {"bev",       "inference",      "prototypes", "traversability",
                                                 "obstacles", "obstacles_wait", "publish",    "end_to_end"};
        // One row per frame (what a soak or a profile looks at), streamed into the run's staged folder: a run of
        // 10^5 frames holds no growing table in memory.
        const std::string frames_csv_path = (fs::path(options.out) / "frame_timings.csv").string();
        std::ofstream frames_csv(frames_csv_path);
        if (!frames_csv)
            throw InputError(frames_csv_path + ": cannot create the per-frame timings");
        frames_csv << "stem";
        for (const std::string &stage : stages)
            frames_csv << ',' << stage << "_ms";
        frames_csv << ",prototypes,coverage,rss_mib,heap_in_use_mib,heap_kept_free_mib\n";
        std::vector<std::vector<double>> stage_ms(stages.size());
        LiveRunSummary summary;
        nlohmann::json notes = nlohmann::json::array();

        for (std::size_t index = 0; index < drive.frames().size(); ++index)
        {
            const drive::Frame &frame = drive.frames()[index];
            const online::LiveFrame live = online::liveFrameFromDrive(drive, frame);
            const online::CostLayerFrame result = costs.update(live);

            const fs::path out(options.out);
            eval::writeTraversabilityPng((out / "traversability" / (frame.stem + ".png")).string(), result.traversability,
                                         result.known);
            writePngAtomically((out / "cost" / (frame.stem + ".png")).string(), nav2Costs(result));
            const online::CostLayerTimings &t = result.timings;
            const double values[] = {t.bev_ms,       t.inference_ms,      t.prototypes_ms, t.traversability_ms,
                                     t.obstacles_ms, t.obstacles_wait_ms, t.publish_ms,    t.total_ms};
            for (std::size_t s = 0; s < stages.size(); ++s)
                stage_ms[s].push_back(values[s]);
            summary.prototypes.push_back(result.prototypes);
            summary.coverage.push_back(static_cast<double>(cv::countNonZero(result.observed)) /
                                       static_cast<double>(result.observed.total()));
            summary.published += result.published ? 1 : 0;
            for (const std::string &note : result.notes)
                notes.push_back(frame.stem + ": " + note);

            std::vector<curves::Pose2D> path;
            if (options.goal && result.published)
            {
                ++summary.plans_tried;
                const curves::Pose2D start = planarPose(*live.T_odom_vehicle);
                PlanRequest request;
                request.start = start;
                request.goal = {options.goal->x(), options.goal->y(),
                                std::atan2(options.goal->y() - start.y, options.goal->x() - start.x)};
                request.planner = "hybrid_astar";
                request.seed.reset();  // Hybrid-A* is deterministic; OMPL would refuse a reseed every frame
                request.time_limit = options.plan_time;
                try
                {
                    PlanningJob job(layer.latest()->map, planning);
                    const PlanResult plan = job.solve(request);
                    summary.plans_solved += plan.solved ? 1 : 0;
                    path = plan.densified;
                    plans_csv << frame.stem << ',' << plan.solved << ',' << plan.exact << ',' << plan.cost << ','
                              << plan.length_m << ',' << plan.time_s << ",\n";
                }
                catch (const InputError &e)  // start or goal off the live map or blocked: this frame has no plan
                {
                    std::string reason = e.what();
                    std::replace(reason.begin(), reason.end(), ',', ';');
                    plans_csv << frame.stem << ",0,0,,,," << reason << "\n";
                }
            }

            if (std::find(preview.begin(), preview.end(), index) != preview.end())
            {
                std::vector<cv::Mat> tiles{captionedTile(result.bev_rgb, "BEV " + frame.stem),
                                           captionedTile(colourTraversability(result), "traversability")};
                tiles.push_back(drive.spec().gt ? captionedTile(colourGroundTruth(drive.loadGroundTruth(frame)), "ground truth")
                                                : captionedTile(cv::Mat(), "no ground truth"));
                if (result.published)
                {
                    MapCanvas canvas(*layer.latest()->map, 300);  // the preview tile edge [px]
                    if (!path.empty())
                        canvas.drawPath(path, cv::Scalar(255, 80, 0), 2);
                    tiles.push_back(captionedTile(canvas.image(), options.goal ? "odom map + plan" : "odom map"));
                }
                else
                    tiles.push_back(captionedTile(cv::Mat(), "no map (no pose)"));
                cv::Mat row;
                cv::hconcat(tiles, row);
                preview_rows.push_back(row);
            }
            ++summary.frames;
            const double rss = residentSetMiB();
            if (index == 0)
                summary.rss_mib_after_first_frame = rss;
            if (index + 1 == warmUpFrames(drive.frames().size()))
                summary.rss_mib_after_warm_up = rss;
            summary.rss_mib_at_end = rss;
            summary.rss_mib_peak = std::max(summary.rss_mib_peak, rss);
            frames_csv << frame.stem;
            for (const double ms : values)
                frames_csv << ',' << ms;
            // mallinfo2 walks every free chunk (4.7 ms with 10^5 of them, measured): every tenth frame only.
            constexpr std::size_t kFramesPerHeapSample = 10;
            const std::optional<online::HeapUsage> heap =
                index % kFramesPerHeapSample == 0 ? online::heapUsage() : std::nullopt;
            frames_csv << ',' << result.prototypes << ',' << summary.coverage.back() << ',' << rss << ',';
            if (heap)
                frames_csv << heap->in_use_mib << ',' << heap->kept_free_mib;
            else
                frames_csv << ',';
            frames_csv << '\n';
            if (progress)
                progress(index + 1, drive.frames().size(), result);
        }

        double total_ms = 0.0;
        for (const double ms : stage_ms.back())
            total_ms += ms;
        summary.frames_per_second = total_ms > 0.0 ? 1000.0 * summary.frames / total_ms : 0.0;
        nlohmann::ordered_json timings;
        for (std::size_t s = 0; s < stages.size(); ++s)
        {
            StageTiming timing{stages[s], percentile(stage_ms[s], 0.5), percentile(stage_ms[s], 0.95)};
            summary.timings.push_back(timing);
            timings[stages[s]] = {{"p50_ms", timing.p50_ms}, {"p95_ms", timing.p95_ms}};
        }

        const fs::path out(options.out);
        costs.prototypes().save((out / "prototypes.json").string());
        if (!preview_rows.empty())
        {
            cv::Mat montage;
            cv::vconcat(preview_rows, montage);
            writePngAtomically((out / "preview.png").string(), montage);
        }
        if (options.goal)
            io::writeTextFileAtomically((out / "plans.csv").string(), plans_csv.str());
        frames_csv.close();
        if (!frames_csv)
            throw InputError(frames_csv_path + ": cannot write the per-frame timings");
        nlohmann::ordered_json run;
        run["drive"] = drive.folder();
        run["method"] = options.method.empty() ? "trav-" + std::string(online::toString(options.prototypes.mode)) : options.method;
        run["frames"] = summary.frames;
        run["model"] = options.model;
        run["calibration"] = options.calibration.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(options.calibration);
        const online::SimilarityMapping &mapping = layer_options.mapping;
        run["similarity_mapping"] =
            mapping.kind == online::SimilarityMapping::Kind::Logistic
                ? nlohmann::ordered_json{{"kind", "logistic"}, {"centre", mapping.centre}, {"width", mapping.width}}
                : nlohmann::ordered_json{{"kind", "linear"}, {"zero_at", mapping.zero_at}, {"one_at", mapping.one_at}};
        run["device"] = options.device;
        run["published"] = summary.published;
        run["timings"] = timings;
        run["frames_per_second"] = summary.frames_per_second;
        run["prototypes"] = summary.prototypes;
        run["coverage"] = {{"mean", summary.coverage.empty() ? 0.0
                                                             : std::accumulate(summary.coverage.begin(), summary.coverage.end(), 0.0) /
                                                                   static_cast<double>(summary.coverage.size())},
                           {"median", percentile(summary.coverage, 0.5)},
                           {"definition", "observed cells / BEV cells, per frame"}};
        const auto finite = [](double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(); };
        run["memory"] = {{"rss_mib_after_first_frame", finite(summary.rss_mib_after_first_frame)},
                         {"warm_up_frames", warmUpFrames(summary.frames)},
                         {"rss_mib_after_warm_up", finite(summary.rss_mib_after_warm_up)},
                         {"rss_mib_at_end", finite(summary.rss_mib_at_end)},
                         {"rss_mib_peak", finite(summary.rss_mib_peak)},
                         {"growth_after_warm_up", finite(summary.rss_mib_peak / summary.rss_mib_after_warm_up - 1.0)}};
        if (options.goal)
            run["plans"] = {{"tried", summary.plans_tried},
                            {"solved", summary.plans_solved},
                            {"footprint",
                             {{"length", planning.footprint.length},
                              {"width", planning.footprint.width},
                              {"rear_overhang", planning.footprint.rear_overhang}}},
                            {"turning_radius", planning.turning_radius}};
        run["notes"] = notes;
        io::writeTextFileAtomically((out / "run.json").string(), run.dump(2) + "\n");
        return summary;
    }
}  // namespace trav::app
