// The bad-input catalogue (docs/RELIABILITY.md): every command and every loader given a bad input exits with
// code 2, names the file, field or value in its message, and writes nothing (no --out, no staging folder).
// One valid drive, dataset and model are made once; each case breaks one thing in a copy of them.
#include "CliRunner.h"
#include "TempDir.h"
#include "trav/core/TraversabilityMap.h"
#include "trav/io/RecordedMapIO.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

namespace trav
{
    namespace fs = std::filesystem;

    namespace
    {
        std::string readText(const fs::path &path)
        {
            std::ifstream in(path, std::ios::binary);
            return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
        }

        void writeText(const fs::path &path, const std::string &text)
        {
            fs::create_directories(path.parent_path());
            std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
        }

        /// Replaces the first \p from in the file by \p to; fails the test when \p from is not there.
        void replaceIn(const fs::path &path, const std::string &from, const std::string &to)
        {
            std::string text = readText(path);
            const std::size_t at = text.find(from);
            ASSERT_NE(at, std::string::npos) << path << " holds no '" << from << "'";
            text.replace(at, from.size(), to);
            writeText(path, text);
        }

        /// A PNG signature and an IHDR chunk declaring width x height, and nothing else: what a 440 KB PNG
        /// of 20000 x 20000 pixels looks like to a reader that trusts its header.
        void writePngHeaderOnly(const fs::path &path, std::uint32_t width, std::uint32_t height)
        {
            std::string bytes = "\x89PNG\r\n\x1a\n";
            const auto big = [&bytes](std::uint32_t value) {
                for (int shift = 24; shift >= 0; shift -= 8)
                    bytes += static_cast<char>((value >> shift) & 0xFF);
            };
            big(13);
            bytes += "IHDR";
            big(width);
            big(height);
            bytes += std::string("\x08\x00\x00\x00\x00", 5);  // 8-bit grey
            big(0);                                           // CRC: never reached
            writeText(path, bytes);
        }

        struct Case
        {
            std::string arguments;  ///< after `trav`, without --out
            std::string expected;   ///< what the message must name
            bool with_out = true;   ///< append --out OUT (the output that must stay absent)
        };
    }  // namespace

    TEST(BadInputCatalogue, EveryCommandAndLoaderExitsTwoNamesTheProblemAndWritesNothing)
    {
        const test::TempDir dir;
        const fs::path root = dir.path();
        const auto at = [&](const std::string &name) { return (root / name).string(); };

        // The valid inputs each case breaks one thing of.
        TraversabilityMap map(GridGeometry(0.5, {0.0, 0.0}, 60, 40));
        for (int y = 0; y < 40; ++y)
            for (int x = 0; x < 60; ++x)
                map.setObserved({x, y}, 1.0F);
        const std::string good_map = at("map.yaml");
        io::saveRecordedMap(map, good_map);
        test::CliOutcome made = test::runTrav("simulate --scenario offroad-summer --seed 4 --frames 8 --lidar-beams 16 "
                                              "--out " + at("drive"));
        ASSERT_EQ(made.exit_code, 0) << made.output;
        made = test::runTrav("bev --drive " + at("drive") + " --out " + at("data"));
        ASSERT_EQ(made.exit_code, 0) << made.output;
        writeText(at("tiny.yaml"),
                  "network: {backbone: resnet18, input_channels: rgb, feature_dim: 8, base_width: 4, bev_rows: 300,"
                  " bev_cols: 300, resolution: 0.2}\n"
                  "loss: {cluster_counts: [2, 4], queue_capacity: 256, pixels_per_class: 32, warmup_epochs: 1}\n"
                  "training: {epochs: 1, batch_size: 2, learning_rate: 1.0e-3, max_steps_per_epoch: 1, seed: 3}\n");
        made = test::runTrav("train --data " + at("data") + " --config " + at("tiny.yaml") + " --out " + at("model"));
        ASSERT_EQ(made.exit_code, 0) << made.output;

        const auto copyOf = [&](const std::string &from, const std::string &name) {
            fs::copy(root / from, root / name, fs::copy_options::recursive);
            return root / name;
        };
        const std::string query = " --start 2,2,0 --goal 20,10,0";

        // Map files (nav2 map_server YAML + image, trav recorded maps, MovingAI).
        writeText(at("maps/huge_res.yaml"), "image: ok.pgm\nresolution: 1e300\norigin: [0, 0, 0]\nnegate: 0\n"
                                            "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
        writeText(at("maps/ok.pgm"), "P5 4 4 255\n" + std::string(16, '\xfe'));
        writeText(at("maps/huge_png.yaml"), "image: huge.png\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\n"
                                            "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
        writePngHeaderOnly(root / "maps/huge.png", 20000, 20000);
        writeText(at("maps/cut_png.yaml"), "image: cut.png\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\n"
                                           "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
        writePngHeaderOnly(root / "maps/cut.png", 40, 40);
        writeText(at("maps/no_image.yaml"), "image: absent.png\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\n"
                                            "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
        writeText(at("maps/nan_origin.yaml"), "image: ok.pgm\nresolution: 0.05\norigin: [.nan, 0, 0]\nnegate: 0\n"
                                              "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
        writeText(at("maps/far_origin.yaml"), "image: ok.pgm\nresolution: 0.05\norigin: [1e15, 0, 0]\nnegate: 0\n"
                                              "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
        writeText(at("maps/thresholds.yaml"), "image: ok.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\n"
                                              "occupied_thresh: 0.1\nfree_thresh: 0.5\n");
        writeText(at("maps/syntax.yaml"), "image: ok.pgm\nresolution: [0.05\n");
        writeText(at("maps/maxval.yaml"), "image: maxval.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\n"
                                          "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
        writeText(at("maps/maxval.pgm"), "P5 4 4 100\n" + std::string(16, '\x10'));
        writeText(at("maps/twice.yaml"), "image: ok.pgm\nresolution: 0.05\nresolution: 5\norigin: [0, 0, 0]\n"
                                         "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
        writeText(at("maps/deep.yaml"), "image: ok.pgm\nresolution: 0.05\norigin: " + std::string(5000, '[') + "\n");
        writeText(at("maps/huge.map"), "type octile\nheight 100000\nwidth 100000\nmap\n...\n");
        writeText(at("maps/char.map"), "type octile\nheight 2\nwidth 3\nmap\n...\n.?.\n");
        writeText(at("maps/rows.map"), "type octile\nheight 3\nwidth 3\nmap\n...\n...\n");
        writeText(at("maps/type.map"), "type hexagonal\nheight 2\nwidth 2\nmap\n..\n..\n");
        const fs::path recorded = copyOf("map.yaml", "maps/recorded.yaml");
        replaceIn(recorded, "resolution: 0.5", "resolution: -0.5");
        fs::create_directories(root / "maps/a_folder.yaml");

        // Drives (drive.yaml, frames.csv, poses.csv, sweeps, camera images).
        const fs::path drive_syntax = copyOf("drive", "drive_syntax");
        writeText(drive_syntax / "drive.yaml", readText(drive_syntax / "drive.yaml") + "lidar: [\n");
        const fs::path drive_format = copyOf("drive", "drive_format");
        replaceIn(drive_format / "drive.yaml", "format: trav-drive/1", "format: trav-drive/9");
        const fs::path drive_rigid = copyOf("drive", "drive_rigid");
        replaceIn(drive_rigid / "drive.yaml", "T_vehicle_lidar: [1, 0, 0,", "T_vehicle_lidar: [2, 0, 0,");
        const fs::path drive_fx = copyOf("drive", "drive_fx");
        replaceIn(drive_fx / "drive.yaml", "K: [400,", "K: [-400,");
        const fs::path drive_twice = copyOf("drive", "drive_twice");
        writeText(drive_twice / "drive.yaml", readText(drive_twice / "drive.yaml") + "pose_max_gap: 5\n");
        const fs::path drive_poses = copyOf("drive", "drive_poses");
        replaceIn(drive_poses / "poses.csv", "\n0.02,", "\nzero,");
        const fs::path drive_stamps = copyOf("drive", "drive_stamps");
        replaceIn(drive_stamps / "poses.csv", "\n0.02,", "\n-1,");
        const fs::path drive_frames = copyOf("drive", "drive_frames");
        replaceIn(drive_frames / "frames.csv", "stamp,lidar,camera_front", "stamp,lidar");
        const fs::path drive_missing_sweep = copyOf("drive", "drive_missing_sweep");
        fs::remove(drive_missing_sweep / "lidar/000001.bin");
        const fs::path drive_cut_sweep = copyOf("drive", "drive_cut_sweep");
        fs::resize_file(drive_cut_sweep / "lidar/000001.bin", 7);
        const fs::path drive_pcd = copyOf("drive", "drive_pcd");
        replaceIn(drive_pcd / "frames.csv", "lidar/000001.bin", "lidar/000001.pcd");
        writeText(drive_pcd / "lidar/000001.pcd", "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n"
                                                 "COUNT 1 1 1\nWIDTH 100000000\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\n"
                                                 "POINTS 100000000\nDATA binary\n1234");
        const fs::path drive_pcd_fields = copyOf("drive", "drive_pcd_fields");
        replaceIn(drive_pcd_fields / "frames.csv", "lidar/000001.bin", "lidar/000001.pcd");
        writeText(drive_pcd_fields / "lidar/000001.pcd", "VERSION 0.7\nFIELDS x y\nSIZE 4 4\nTYPE F F\nCOUNT 1 1\n"
                                                         "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2\n");
        const fs::path drive_huge_image = copyOf("drive", "drive_huge_image");
        writePngHeaderOnly(drive_huge_image / "camera_front/000001.png", 20000, 20000);
        const fs::path drive_small_image = copyOf("drive", "drive_small_image");
        writePngHeaderOnly(drive_small_image / "camera_front/000002.png", 32, 32);
        const fs::path drive_cut_image = copyOf("drive", "drive_cut_image");
        fs::resize_file(drive_cut_image / "camera_front/000001.png", 100);
        const fs::path drive_gt = copyOf("drive", "drive_gt");
        writePngHeaderOnly(drive_gt / "gt/000001.png", 30, 30);

        // Datasets (index.csv, BEV and label images), models, banks, calibrations, configs, predictions.
        const fs::path data_index = copyOf("data", "data_index");
        writeText(data_index / "index.csv", "not,a,dataset,index\n");
        const fs::path data_label = copyOf("data", "data_label");
        writePngHeaderOnly(data_label / "labels/000001.png", 20000, 20000);
        const fs::path model_yaml = copyOf("model", "model_yaml");
        writeText(model_yaml / "model.yaml", "format: trav-model/1\nnetwork: [\n");
        const fs::path data_unmarked = copyOf("data", "data_unmarked");
        fs::remove(data_unmarked / "trav.complete");
        const fs::path model_unmarked = copyOf("model", "model_unmarked");
        fs::remove(model_unmarked / "trav.complete");
        writeText(at("pred_unmarked/run.json"), "{\"method\": \"trav-adaptive\"}");
        writePngHeaderOnly(root / "pred_unmarked/traversability/000001.png", 300, 300);
        const fs::path model_resume = copyOf("model", "model_resume");
        writeText(at("config_rate.yaml"), readText(root / "tiny.yaml"));
        replaceIn(root / "config_rate.yaml", "learning_rate: 1.0e-3", "learning_rate: 5.0e-3");
        const fs::path model_weights = copyOf("model", "model_weights");
        fs::resize_file(model_weights / "weights.pt", 64);
        writeText(at("bank_syntax.json"), "{\"format\": \"trav-prototypes/1\", \"prototypes\": [[1, 0");
        writeText(at("bank_dim.json"), "{\"format\": \"trav-prototypes/1\", \"dimension\": 3, \"prototypes\": [[1, 0, 0]]}");
        writeText(at("calibration.json"), "{\"format\": \"trav-calibration/1\", \"probability\": [0.5]}");
        writeText(at("mapping.json"), "{\"kind\": \"logistic\", \"slope\": \"steep\"}");
        writeText(at("config_epochs.yaml"), readText(root / "tiny.yaml") + "\n");
        replaceIn(root / "config_epochs.yaml", "epochs: 1,", "epochs: -3,");
        writeText(at("config_key.yaml"), readText(root / "tiny.yaml") + "trainng: {epochs: 2}\n");
        writeText(at("config_syntax.yaml"), "network: {backbone: resnet18\n");
        writeText(at("config_twice.yaml"), readText(root / "tiny.yaml"));
        replaceIn(root / "config_twice.yaml", "seed: 3}", "seed: 3, epochs: 40}");
        writeText(at("config_backbone.yaml"), readText(root / "tiny.yaml"));
        replaceIn(root / "config_backbone.yaml", "resnet18", "resnet7");
        writeText(at("pred_size/traversability/000001.png"), "");
        writePngHeaderOnly(root / "pred_size/traversability/000001.png", 20000, 20000);
        fs::create_directories(root / "pred_empty/traversability");

        const std::string drive = at("drive"), data = at("data"), model = at("model");
        const std::vector<Case> cases = {
            // trav plan, bench, export-costmap: the map loaders and the query.
            {"plan --map " + at("maps/missing.yaml") + query, "missing.yaml"},
            {"plan --map " + at("maps/a_folder.yaml") + query, "a_folder.yaml"},
            {"plan --map " + at("maps/huge_res.yaml") + query, "kMaxGridExtent"},
            {"plan --map " + at("maps/huge_png.yaml") + query, "20000 x 20000"},
            {"plan --map " + at("maps/cut_png.yaml") + query, "cut.png"},
            {"plan --map " + at("maps/no_image.yaml") + query, "absent.png"},
            {"plan --map " + at("maps/nan_origin.yaml") + query, "origin"},
            {"plan --map " + at("maps/far_origin.yaml") + query, "kMaxGridCoordinate"},
            {"plan --map " + at("maps/thresholds.yaml") + query, "thresh"},
            {"plan --map " + at("maps/syntax.yaml") + query, "syntax.yaml"},
            {"plan --map " + at("maps/maxval.yaml") + query, "maxval"},
            {"plan --map " + at("maps/twice.yaml") + query, "'resolution' is given twice"},
            {"plan --map " + at("maps/deep.yaml") + query, "kMaxNestingDepth"},
            {"plan --map " + at("maps/huge.map") + query, "100000 x 100000"},
            {"plan --map " + at("maps/char.map") + query, "'?'"},
            {"plan --map " + at("maps/rows.map") + query, "height"},
            {"plan --map " + at("maps/type.map") + query, "hexagonal"},
            {"plan --map " + at("maps/recorded.yaml") + query, "resolution"},
            {"plan --map " + good_map + " --start 2,2,inf --goal 20,10,0", "--start"},
            {"plan --map " + good_map + " --start 2,2 --goal 20,10,0", "--start"},
            {"plan --map " + good_map + " --start 2,2,0 --goal 200,10,0", "outside the map"},
            {"plan --map " + good_map + query + " --cost quadratic", "quadratic"},
            {"plan --map " + good_map + query + " --unknown maybe", "maybe"},
            {"plan --map " + good_map + query + " --lethal-probability 2", "lethal"},
            {"plan --map " + good_map + query + " --cost-weight -1", "weight"},
            {"plan --map " + good_map + query + " --footprint 4,2", "--footprint"},
            {"plan --map " + good_map + query + " --time -1", "--time"},
            {"bench --map " + good_map + " --query '2,2,0;20,10'", "query"},
            {"bench --map " + good_map + " --planners hybrid_astar,warp_drive", "warp_drive"},
            {"bench --map " + good_map + " --queries 0", "queries"},
            {"export-costmap --map " + at("maps/huge.map"), "100000 x 100000"},
            {"export-costmap --map " + good_map + " --inscribed-radius -2", "inscribed"},
            // trav simulate.
            {"simulate --frames 1000000", "frames"},
            {"simulate --lidar-beams 0", "beams"},
            {"simulate --lidar-rate 0", "rate"},
            {"simulate --white-balance 1,1", "white"},
            {"simulate --exposure nan", "exposure"},
            // trav bev: the drive loaders (drive.yaml, frames.csv, poses.csv, PCD / KITTI sweeps, images).
            {"bev --drive " + drive_syntax.string(), "drive.yaml"},
            {"bev --drive " + drive_format.string(), "trav-drive/9"},
            {"bev --drive " + drive_rigid.string(), "T_vehicle_lidar"},
            {"bev --drive " + drive_fx.string(), "K"},
            {"bev --drive " + drive_twice.string(), "'pose_max_gap' is given twice"},
            {"bev --drive " + drive_poses.string(), "poses.csv"},
            {"bev --drive " + drive_stamps.string(), "poses.csv"},
            {"bev --drive " + drive_frames.string(), "frames.csv"},
            {"bev --drive " + drive_missing_sweep.string(), "000001.bin"},
            {"bev --drive " + drive_cut_sweep.string(), "000001.bin"},
            {"bev --drive " + drive_pcd.string(), "100000000"},
            {"bev --drive " + drive_pcd_fields.string(), "'z'"},
            {"bev --drive " + drive_huge_image.string(), "20000 x 20000"},
            {"bev --drive " + drive_cut_image.string(), "000001.png"},
            {"bev --drive " + drive_small_image.string(), "must be 640 x 400"},
            {"run --drive " + drive_small_image.string() + " --model " + model, "must be 640 x 400"},
            {"bev --drive " + at("no_drive"), "no_drive"},
            // trav train: the dataset, the config, the device.
            {"train --data " + at("no_data") + " --config " + at("tiny.yaml"), "no_data"},
            {"train --data " + data_index.string() + " --config " + at("tiny.yaml"), "index.csv"},
            {"train --data " + data_label.string() + " --config " + at("tiny.yaml"), "20000 x 20000"},
            {"train --data " + data_unmarked.string() + " --config " + at("tiny.yaml"), "incomplete"},
            {"train --data " + data + " --config " + at("no_config.yaml"), "no_config.yaml"},
            {"train --data " + data + " --config " + at("config_epochs.yaml"), "epochs"},
            {"train --data " + data + " --config " + at("config_key.yaml"), "trainng"},
            {"train --data " + data + " --config " + at("config_syntax.yaml"), "config_syntax.yaml"},
            {"train --data " + data + " --config " + at("config_backbone.yaml"), "resnet7"},
            {"train --data " + data + " --config " + at("config_twice.yaml"), "'training.epochs' is given twice"},
            {"train --data " + data + " --config " + at("tiny.yaml") + " --device tpu", "tpu"},
            {"train --data " + data + " --config " + at("config_rate.yaml") + " --resume --out " + model_resume.string(),
             "learning_rate", false},
            // trav run: the model, the bank, the calibration, the mapping, the options.
            {"run --drive " + drive + " --model " + at("no_model"), "no_model"},
            {"run --drive " + drive + " --model " + model_yaml.string(), "model.yaml"},
            {"run --drive " + drive + " --model " + model_unmarked.string(), "incomplete"},
            {"run --drive " + drive + " --model " + model_weights.string(), "weights.pt"},
            {"run --drive " + drive + " --model " + model + " --bank " + at("bank_syntax.json"), "bank_syntax.json"},
            {"run --drive " + drive + " --model " + model + " --bank " + at("bank_dim.json"), "bank_dim.json"},
            {"run --drive " + drive + " --model " + model + " --calibration " + at("calibration.json"), "calibration.json"},
            {"run --drive " + drive + " --model " + model + " --similarity-mapping " + at("mapping.json"), "mapping.json"},
            {"run --drive " + drive + " --model " + model + " --alpha 1.5", "1.5"},
            {"run --drive " + drive + " --model " + model + " --momentum -0.5", "momentum"},
            {"run --drive " + drive + " --model " + model + " --capacity 0", "capacity"},
            {"run --drive " + drive + " --model " + model + " --min-support 0", "min_support"},
            {"run --drive " + drive + " --model " + model + " --prototypes both", "both"},
            {"run --drive " + drive_huge_image.string() + " --model " + model, "20000 x 20000"},
            // trav predict, eval, calibrate: datasets, models and prediction folders.
            {"predict --data " + data + " --model " + data, "model.yaml"},
            {"predict --data " + data_index.string() + " --model " + model, "index.csv"},
            {"eval --drive " + drive + " --pred " + at("no_pred"), "no_pred"},
            {"eval --drive " + drive + " --pred " + at("pred_empty"), "pred_empty"},
            {"eval --drive " + drive + " --pred " + at("pred_unmarked"), "incomplete"},
            {"calibrate --data " + data + " --pred " + at("pred_unmarked"), "incomplete"},
            {"predict --data " + data_unmarked.string() + " --model " + model, "incomplete"},
            {"eval --drive " + drive + " --pred " + at("pred_size"), "20000 x 20000"},
            {"eval --drive " + drive_gt.string() + " --pred " + at("pred_size"), "000001.png"},
            {"calibrate --data " + at("no_data") + " --pred " + at("pred_size"), "no_data"},
            {"calibrate --data " + data + " --pred " + at("pred_size"), "20000 x 20000"},
            // trav drive, reproduce.
            {"drive --model " + at("no_model"), "no_model"},
            {"drive --model " + model + " --scenario moon", "moon"},
            {"drive --model " + model + " --time-of-day noon", "noon"},
            {"drive --model " + model + " --goal 10,nan", "--goal"},
            {"drive --model " + model + " --frames-per-second 0", "frames"},
            {"reproduce --scenario moon", "moon"},
            {"reproduce --quick --config " + model + "/training.yaml", "config"},
            {"reproduce --config " + at("no_config.yaml"), "no_config.yaml"},
        };

        const std::string out = at("out");
        for (const Case &c : cases)
        {
            const std::string arguments = c.arguments + (c.with_out ? " --out " + out : std::string());
            const test::CliOutcome outcome = test::runTrav(arguments);
            EXPECT_EQ(outcome.exit_code, 2) << "trav " << arguments << "\n" << outcome.output;
            EXPECT_NE(outcome.output.find(c.expected), std::string::npos)
                << "trav " << arguments << "\nexpected the message to name '" << c.expected << "':\n" << outcome.output;
            EXPECT_FALSE(fs::exists(out)) << "trav " << arguments << " wrote " << out;
            for (const fs::directory_entry &entry : fs::directory_iterator(root))
                EXPECT_EQ(entry.path().filename().string().rfind(".out.", 0), std::string::npos)
                    << "trav " << arguments << " left " << entry.path();
            fs::remove_all(out);
        }
        EXPECT_TRUE(fs::exists(model_resume / "trav.complete")) << "a refused --resume changed the model folder";
        EXPECT_GE(cases.size(), 60U);
    }
}  // namespace trav
