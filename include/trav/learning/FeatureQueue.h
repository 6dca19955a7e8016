#pragma once
/// \file
/// \brief A fixed-capacity FIFO of feature vectors: the method paper's Q_trav / Q_untrav (section III-C),
/// which carry the features of past batches for the K-means prototypes of eq. 6.

#include <ATen/core/Tensor.h>

#include <cstdint>

namespace trav::learning
{
    /// \brief A ring buffer of `capacity` rows of D features (detached copies) on one device. Once full it
    /// keeps exactly `capacity` rows, the newest.
    class FeatureQueue
    {
    public:
        /// \throws InputError when capacity < 1 or dim < 1.
        FeatureQueue(int64_t capacity, int64_t dim);

        /// \brief Appends the rows of `features` ([n, D]; detached and copied to the queue's storage, which
        /// moves to their device and type on the first push). With n > capacity only the last capacity rows
        /// are kept. \throws InputError on a wrong shape.
        void push(const at::Tensor &features);
        /// \brief The rows held [size(), D] (a copy, oldest first).
        at::Tensor contents() const;
        int64_t size() const
        {
            return size_;
        }
        int64_t capacity() const
        {
            return capacity_;
        }
        void clear();

    private:
        int64_t capacity_;
        int64_t dim_;
        at::Tensor storage_;  ///< [capacity, D]; undefined before the first push
        int64_t next_ = 0;    ///< where the next row goes
        int64_t size_ = 0;
    };
}  // namespace trav::learning
