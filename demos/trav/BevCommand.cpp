// trav bev: a drive's BEVs (section III-A) and self-supervised labels (section III-B) as a training dataset,
// with the labels' precision against the drive's ground truth and a preview picture.
#include "../app/CliSupport.h"
#include "../app/DatasetPreview.h"
#include "Commands.h"

#include "trav/io/StagedFolder.h"

#include "trav/core/Error.h"
#include "trav/dataset/BevDataset.h"

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

namespace trav::app
{
    namespace
    {
        struct BevCli
        {
            std::string drive;
            std::string out;
            std::size_t preview_frames = 4;
            std::string camera;
            bool overwrite = false;
        };

        void printPrecision(const dataset::DatasetSummary &summary)
        {
            if (summary.truth == dataset::TruthSource::None)
            {
                std::cout << "label precision: not measured (the drive has neither gt/ nor point labels)\n";
                return;
            }
            const auto line = [](const char *name, const labels::ClassScore &score) {
                std::printf("  %-16s precision %.4f (%zu of %zu labelled cells correct), recall %.4f (of %zu)\n", name,
                            score.precision(), score.correct, score.labelled, score.recall(), score.truth);
            };
            std::cout << "label precision against " << dataset::toString(summary.truth) << ":\n";
            line("traversable", summary.total.traversable);
            line("non-traversable", summary.total.non_traversable);
            std::cout << "  " << summary.total.unscored_labelled << " labelled cells had no truth (not scored)\n";
            std::cout.flush();
        }

        int runBev(const BevCli &cli)
        {
            if (cli.preview_frames == 0)
                throw InputError("--preview-frames: must be >= 1");
            const drive::Drive drive = drive::Drive::open(cli.drive);
            drive.requireFrameFiles();  // a broken frame fails the command before any work
            if (!cli.camera.empty() && !drive.spec().camera(cli.camera))
                throw InputError("--camera: the drive has no camera '" + cli.camera + "'");
            if (cli.overwrite)
                dataset::requireOnlyDatasetEntries(cli.out);
            io::StagedFolder out(cli.out, cli.overwrite);
            dataset::DatasetOptions options;
            DatasetPreview preview(drive.frames().size(), cli.preview_frames);
            const dataset::FrameObserver draw = preview.observer(cli.camera);
            ProgressBar progress("bev + labels", drive.frames().size());
            const dataset::DatasetSummary summary = dataset::buildDataset(
                drive, out.path(), options,
                [&](std::size_t index, std::size_t count, const dataset::FrameProducts &products) {
                    draw(index, count, products);
                    progress.advance(1, products.frame.stem);
                });
            progress.finish();
            const std::string preview_path = (std::filesystem::path(out.path()) / "preview.png").string();
            if (!summary.frames.empty())
                preview.save(preview_path);
            out.commit();
            std::cout << "trav bev: " << summary.frames.size() << " frames -> " << cli.out
                      << " (bev_rgb/, bev_geom/, labels/, index.csv, dataset.json, preview.png)\n";
            double coverage = 0.0;
            for (const dataset::DatasetFrame &frame : summary.frames)
                coverage += static_cast<double>(frame.observed_cells) /
                            (static_cast<double>(options.bev.rows) * options.bev.cols * static_cast<double>(summary.frames.size()));
            std::cout << "BEV coverage: " << coverage << " of the cells observed (mean over the frames)\n";
            printPrecision(summary);
            return kExitSuccess;
        }
    }  // namespace

    void addBevCommand(CLI::App &app, CommandRunner &run)
    {
        auto cli = std::make_shared<BevCli>();
        CLI::App *command = app.add_subcommand(
            "bev", "build the BEVs and self-supervised labels of a drive (the training dataset) with a preview");
        command->add_option("--drive", cli->drive, "trav-drive/1 drive folder")->required();
        command->add_option("--out", cli->out, "dataset folder to write (must not exist or be empty)")->required();
        command->add_option("--preview-frames", cli->preview_frames, "frames shown in preview.png")
            ->capture_default_str();
        command->add_option("--camera", cli->camera, "camera shown in the preview (default: the first)");
        command->add_flag("--overwrite", cli->overwrite, "replace an earlier dataset in --out");
        command->callback([cli, &run] { run = [cli] { return runBev(*cli); }; });
    }
}  // namespace trav::app
