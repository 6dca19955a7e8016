#include "EvalTestDrive.h"

#include "trav/io/StagedFolder.h"

#include <opencv2/imgcodecs.hpp>

#include <unistd.h>

#include <fstream>
#include <stdexcept>

namespace trav::eval::test
{
    namespace fs = std::filesystem;

    void writeImage(const fs::path &path, int rows, int cols, int type, int value)
    {
        if (!cv::imwrite(path.string(), cv::Mat(rows, cols, type, cv::Scalar::all(value))))
            throw std::runtime_error("cannot write " + path.string());
    }

    TinyDrive makeTinyDrive(const std::string &name)
    {
        TinyDrive tiny;
        tiny.root = fs::temp_directory_path() / ("trav_eval_" + name + "_" + std::to_string(::getpid()));
        fs::remove_all(tiny.root);
        tiny.drive = tiny.root / "drive";
        tiny.pred = tiny.root / "pred";
        fs::create_directories(tiny.drive / "gt");
        fs::create_directories(tiny.pred / "traversability");
        std::ofstream(tiny.drive / "drive.yaml") << "format: trav-drive/1\nname: tiny\nframes: frames.csv\n"
                                                    "gt:\n  folder: gt\n";
        std::ofstream(tiny.drive / "frames.csv") << "stamp,lidar,camera_front\n"
                                                    "0.0,lidar/000000.bin,camera_front/000000.png\n"
                                                    "0.1,lidar/000001.bin,\n"
                                                    "0.2,lidar/000002.bin,\n";
        std::ofstream(tiny.pred / "run.json") << R"({"drive": "tiny", "method": "toy", "frames": 1})";
        std::ofstream(tiny.pred / io::kCompletionMarker) << "written completely by trav\n";  // as trav run leaves it

        cv::Mat gt0(300, 300, CV_8UC1, cv::Scalar(128));
        gt0(cv::Rect(0, 0, 10, 10)).setTo(255);
        gt0(cv::Rect(0, 10, 10, 10)).setTo(0);
        cv::Mat pred0(300, 300, CV_8UC1, cv::Scalar(255));
        pred0(cv::Rect(0, 0, 5, 10)).setTo(200);
        pred0(cv::Rect(0, 10, 5, 10)).setTo(200);
        pred0(cv::Rect(5, 10, 5, 10)).setTo(0);
        cv::Mat gt1(300, 300, CV_8UC1, cv::Scalar(128));
        gt1(cv::Rect(0, 0, 10, 5)).setTo(255);
        cv::imwrite((tiny.drive / "gt" / "000000.png").string(), gt0);
        cv::imwrite((tiny.drive / "gt" / "000001.png").string(), gt1);
        cv::imwrite((tiny.pred / "traversability" / "000000.png").string(), pred0);
        return tiny;
    }
}  // namespace trav::eval::test
