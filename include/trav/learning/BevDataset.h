#pragma once
/// \file
/// \brief Reads what `trav bev --drive D --out O` writes, for training:
/// - `O/index.csv`: a header row naming the columns; `stem` and `stamp` [s] are read by name, others ignored;
/// - `O/bev_rgb/<stem>.png`: 8-bit, 3 channels (OpenCV's B, G, R order);
/// - `O/bev_geom/<stem>.png` (read for every input layout: it holds the observed flag): 16-bit, 4 channels, the
///   layout of include/trav/bev/BevFiles.h, decoded here
///   again (trav::learning does not link trav::bev): the constants are duplicated in
///   src/learning/BevDataset.cpp (kGeom*), keep them equal to BevFiles.h's;
/// - `O/labels/<stem>.png`: 8-bit, 1 channel: 255 traversable, 0 non-traversable, 128 unlabelled.
/// Image up = vehicle forward. The network input is that of trav::bev::toNetworkInput (InputChannels).

#include "trav/learning/NetworkConfig.h"

#include <ATen/core/Tensor.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace trav::learning
{
    constexpr std::uint8_t kLabelTraversable = 255;     ///< labels/<stem>.png: traversable
    constexpr std::uint8_t kLabelNonTraversable = 0;    ///< labels/<stem>.png: non-traversable
    constexpr std::uint8_t kLabelUnlabelled = 128;      ///< labels/<stem>.png: no label

    /// \brief One frame of a BEV folder.
    struct BevFrame
    {
        std::string dir;    ///< the BEV folder (`trav bev --out`)
        std::string stem;   ///< file stem of its images
        double stamp = 0;   ///< [s]
        std::size_t drive = 0;  ///< index of `dir` among the dataset's folders
        /// \brief Traversable-labelled cells (index.csv's traversable_cells); -1 when the index has no such column.
        long traversable_cells = -1;
    };

    /// \brief One frame, loaded.
    struct BevSample
    {
        at::Tensor input;  ///< [C, H, W] float (NetworkConfig::channels)
        at::Tensor label;  ///< [H, W] uint8: kLabelTraversable / kLabelNonTraversable / kLabelUnlabelled
        /// \brief [H, W] bool: the cells the BEV observed (bev_geom's observed flag, read whatever the input
        /// channels). Eq. 9-11's unlabelled set is the observed unlabelled cells: an unobserved cell has no
        /// terrain to align.
        at::Tensor observed;
    };

    /// \brief Frame indices of a time-ordered split.
    struct DatasetSplit
    {
        std::vector<std::size_t> train;
        /// \brief Held out of the training part to validate on (early stopping); never test frames.
        std::vector<std::size_t> validation;
        std::vector<std::size_t> test;
    };

    /// \brief The frames of one or more BEV folders; images are read on demand.
    class BevDataset
    {
    public:
        /// \brief Reads each folder's index.csv. \param config the channels and BEV size expected.
        /// \throws InputError naming the file: a missing / malformed index.csv (no `stem` or `stamp`
        /// column, a bad stamp, a duplicate stem), no frame at all, bad config.
        BevDataset(const std::vector<std::string> &dirs, const NetworkConfig &config);

        std::size_t size() const
        {
            return frames_.size();
        }
        const BevFrame &frame(std::size_t index) const
        {
            return frames_.at(index);
        }

        /// \brief Reads frame `index`. \throws InputError naming the file when an image or the label is
        /// missing or unreadable, has the wrong depth or channel count, a size other than the config's
        /// bev_rows x bev_cols, or a label value other than 0 / 128 / 255.
        BevSample load(std::size_t index) const;

        /// \brief Per folder, the first `train_fraction` of its frames in time order (by stamp) train, the rest
        /// test (the paper's 60 / 40); of the training part, the last `validation_fraction` (rounded, at least one
        /// frame when > 0, never all) validates instead. Each part keeps time order.
        /// \throws InputError unless 0 < train_fraction < 1 and 0 <= validation_fraction < 1.
        DatasetSplit splitByTime(double train_fraction, double validation_fraction = 0.0) const;

    private:
        NetworkConfig config_;
        std::vector<BevFrame> frames_;
    };
}  // namespace trav::learning
