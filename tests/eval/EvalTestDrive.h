#pragma once
// A tiny drive with ground truth and a prediction folder, written into a temporary folder, for the
// trav::eval tests. Hand-checked content (300 x 300 standard BEV, everything else gt 128 / prediction 255):
//   frames.csv: stems 000000, 000001, 000002.
//   frame 000000: gt rows 0-9 x cols 0-9 = 255 (100 traversable), rows 10-19 x cols 0-9 = 0 (100 not);
//     prediction: traversable block cols 0-4 = 200 (50 scored positives), cols 5-9 = 255 (unobserved);
//     non-traversable block cols 0-4 = 200 (50 negatives tied with the positives), cols 5-9 = 0 (50).
//   frame 000001: gt rows 0-4 x cols 0-9 = 255 (50 traversable); no prediction (frames_missing = 1).
//   frame 000002: no gt, no prediction (frames_without_gt = 1).
// So labelled = 200 + 50 = 250, scored = 150, coverage = 0.6; P = 50, N = 100.
// Groups: 200/254: (50 P, 50 N); 0: (0 P, 50 N).
//   AUROC = (50 * 50 / 2 + 50 * 50) / (50 * 100) = 0.75.  AP = 1 * 50/100 = 0.5.
//   F1 = 2 TP / (TP + FP + P): j = 1: 100 / 150 = 2/3; j = 2: 100 / 200 = 1/2 -> tau* = 200/254,
//   precision 0.5, recall 1, FPR 0.5, FNR 0.
#include <filesystem>
#include <string>

namespace trav::eval::test
{
    struct TinyDrive
    {
        std::filesystem::path root;  // holds drive/ and pred/
        std::filesystem::path drive;
        std::filesystem::path pred;
    };

    /// Writes the tiny drive and prediction under a fresh temporary folder named after `name`.
    TinyDrive makeTinyDrive(const std::string &name);

    /// Writes an 8-bit (or other type) image with OpenCV.
    void writeImage(const std::filesystem::path &path, int rows, int cols, int type, int value);
}  // namespace trav::eval::test
