#include "DepthBuffer.h"

#include <algorithm>
#include <limits>

namespace trav::bev::detail
{
    namespace
    {
        constexpr float kFar = std::numeric_limits<float>::infinity();

        /// out[i] = min of in[(i - before) * stride .. (i + after) * stride] along one line of `count` cells.
        void minAlongLine(const float *in, float *out, int count, std::size_t stride, int before, int after)
        {
            for (int i = 0; i < count; ++i)
            {
                const int first = std::max(0, i - before);
                const int last = std::min(count - 1, i + after);
                float nearest = kFar;
                for (int j = first; j <= last; ++j)
                    nearest = std::min(nearest, in[static_cast<std::size_t>(j) * stride]);
                out[static_cast<std::size_t>(i) * stride] = nearest;
            }
        }
    }  // namespace

    DepthBuffer::DepthBuffer(int width, int height, int cell_px, int dilation)
        : cell_px_(std::max(1, cell_px)),
          inv_cell_px_(1.0f / static_cast<float>(cell_px_)),
          cols_((width + cell_px_ - 1) / cell_px_),
          rows_((height + cell_px_ - 1) / cell_px_),
          dilation_(std::max(0, dilation))
    {
        const std::size_t cells = static_cast<std::size_t>(cols_) * static_cast<std::size_t>(rows_);
        nearest_.assign(cells, kFar);
        spread_.assign(cells, kFar);
        row_pass_.assign(cells, kFar);
    }

    void DepthBuffer::clear()
    {
        std::fill(nearest_.begin(), nearest_.end(), kFar);
    }

    void DepthBuffer::finish()
    {
        if (dilation_ == 0)
        {
            spread_ = nearest_;
            return;
        }
        const std::size_t cols = static_cast<std::size_t>(cols_);
        for (int row = 0; row < rows_; ++row)
            minAlongLine(&nearest_[row * cols], &row_pass_[row * cols], cols_, 1, dilation_, dilation_);
        // Upwards only: a nearer point below in the image is usually nearer ground, not an occluder.
        for (int col = 0; col < cols_; ++col)
            minAlongLine(&row_pass_[static_cast<std::size_t>(col)], &spread_[static_cast<std::size_t>(col)], rows_,
                         cols, dilation_, 0);
    }
}  // namespace trav::bev::detail
