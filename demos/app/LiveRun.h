#pragma once
/// \file
/// \brief `trav run`: a recorded drive through the live cost layer (section III-D), frame by frame as a
/// vehicle would deliver it, with the prediction files of trav-drive/1, per-stage timings, and optional
/// replanning with Hybrid-A* on every published map.

#include "VehiclePlanning.h"

#include "trav/curves/PlanarCurve.h"
#include "trav/online/PrototypeBank.h"
#include "trav/online/TraversabilityCostLayer.h"
#include "trav/plugin/PlanningOptions.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace trav::app
{
    /// \brief What `trav run` does.
    struct LiveRunOptions
    {
        std::string drive;  ///< trav-drive/1 folder
        std::string model;  ///< `trav train` output folder
        std::string out;    ///< output folder (created; must be empty or absent)
        std::string device = "cpu";
        /// \brief LibTorch intra-op CPU threads (0: LibTorch's default), >= 0. One by default: on a 2-core CPU
        /// the obstacle detector runs on the other core (docs/BENCHMARKS.md, "The live loop").
        int threads = 1;
        /// \brief The prototype queue: adaptive (CRP, eq. in section III-D) or fixed, capacity, alpha, momentum,
        /// min_support; they replace a loaded bank's stored options.
        online::PrototypeBankOptions prototypes;
        /// \brief The bank to start from; empty: a fresh queue (Adaptive) or `<model>/prototypes.json`
        /// (Fixed: the training set's prototypes).
        std::string bank;
        std::string method;  ///< run.json's `method`; empty: "trav-<mode>"
        /// \brief A calibration.json (`trav calibrate`) applied to T; empty: T uncalibrated.
        std::string calibration;
        /// \brief Similarity -> T (similarityMappingFor): empty / "linear", "model" or a file.
        std::string similarity_mapping;
        online::CostLayerOptions layer;
        /// \brief Replan to this odom-frame goal [m] every frame (heading: from the vehicle towards it).
        std::optional<Eigen::Vector2d> goal;
        /// \brief The space, costs and unknown policy of the replans; the footprint and turning radius are the
        /// drive's vehicle's (vehicle_planning: its body grown by the margin, its `min_turning_radius` when
        /// drive.yaml gives one, else this turning radius).
        plugin::PlanningOptions planning = defaultLivePlanning();
        VehiclePlanning vehicle_planning;
        double plan_time = 0.5;          ///< Hybrid-A* time limit per frame [s]
        std::size_t preview_frames = 4;  ///< rows of preview.png, >= 1
        /// \brief Live planning: unobserved cells (the LiDAR's blind zone under the vehicle) are allowed at a cost.
        static plugin::PlanningOptions defaultLivePlanning();
        std::string validate() const;
    };

    /// \brief p50 / p95 of one stage [ms].
    struct StageTiming
    {
        std::string stage;
        double p50_ms = 0.0;
        double p95_ms = 0.0;
    };

    /// \brief What came out.
    struct LiveRunSummary
    {
        std::size_t frames = 0;
        std::size_t published = 0;
        std::size_t plans_solved = 0;
        std::size_t plans_tried = 0;
        std::vector<StageTiming> timings;   ///< per stage and "end_to_end"
        double frames_per_second = 0.0;     ///< frames / sum of end-to-end times
        std::vector<std::size_t> prototypes;  ///< the queue size after each frame
        std::vector<double> coverage;  ///< per frame: observed cells / BEV cells
        /// \brief Resident set size of the process [MiB] after the first frame, after the last, and the largest
        /// seen after any frame (NaN where /proc is unavailable): memory must stay flat over a long drive.
        double rss_mib_after_first_frame = 0.0;
        double rss_mib_after_warm_up = 0.0;  ///< after warmUpFrames() frames: the allocators' working set is in place
        double rss_mib_at_end = 0.0;
        double rss_mib_peak = 0.0;
    };

    /// \brief The frames after which a run's memory is taken as warmed up: the first tenth (at least one, at most
    /// 500). A long run's peak resident set after them should stay within a few percent (docs/RELIABILITY.md, soak).
    inline std::size_t warmUpFrames(std::size_t frames)
    {
        return std::clamp<std::size_t>(frames / 10, 1, 500);
    }

    /// \brief The nearest-rank percentile of `values` (`fraction` in (0, 1]; 0 for no values).
    double percentile(std::vector<double> values, double fraction);

    /// \brief The planar pose (x, y, heading of the vehicle's x axis) of a 3D pose.
    curves::Pose2D planarPose(const Eigen::Isometry3d &T);

    /// \brief The similarity -> T rule of a run: `choice` empty or "linear" = the default SimilarityMapping (clamped
    /// cosine), "model" = `<model_dir>/similarity_mapping.json` (the logistic mapping `trav train` fitted on the
    /// training labels; not the default: it lowered AUROC, docs/BENCHMARKS.md), else a mapping file.
    /// \throws InputError naming the file when it does not read.
    online::SimilarityMapping similarityMappingFor(const std::string &model_dir, const std::string &choice);

    /// \brief `layer` with the BEV geometry of `model`, the similarity mapping of `model_dir` / `mapping_choice`
    /// (similarityMappingFor) and, when `calibration` names a file, its calibration.
    /// \throws InputError naming the mapping or calibration file when it does not read.
    online::CostLayerOptions layerOptionsFor(const online::CostLayerOptions &layer,
                                             const learning::TraversabilityModel &model, const std::string &model_dir,
                                             const std::string &mapping_choice, const std::string &calibration);

    /// \brief The prototype bank a live run starts from: `bank_path` when given, else a fresh queue (Adaptive)
    /// or `<model>/prototypes.json` (Fixed: the training set's). \throws InputError when the file is missing
    /// or its dimension is not the model's `dimension`.
    online::PrototypeBank initialPrototypeBank(const std::string &model, const std::string &bank_path,
                                               const online::PrototypeBankOptions &bank_options,
                                               int dimension);

    using FrameDone = std::function<void(std::size_t done, std::size_t total, const online::CostLayerFrame &frame)>;

    /// \brief Runs the drive and writes `out/traversability/<stem>.png` (0..254 = round(254 T), 255
    /// unobserved), `out/cost/<stem>.png` (nav2 costs in the BEV layout: 0..252, 254 lethal, 255 unknown),
    /// `out/run.json` (last), `out/preview.png`, `out/prototypes.json` (the final bank) and, with a goal,
    /// `out/plans.csv`. \throws InputError for bad options or input (nothing is written before they are
    /// checked).
    LiveRunSummary runLiveDrive(const LiveRunOptions &options, const FrameDone &progress = {});
}  // namespace trav::app
