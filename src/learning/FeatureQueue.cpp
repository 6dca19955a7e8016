#include "trav/learning/FeatureQueue.h"

#include "trav/core/Error.h"

#include <ATen/ATen.h>

#include <algorithm>
#include <string>

namespace trav::learning
{
    FeatureQueue::FeatureQueue(int64_t capacity, int64_t dim) : capacity_(capacity), dim_(dim)
    {
        if (capacity < 1 || dim < 1)
            throw InputError("FeatureQueue: capacity and dimension must be >= 1, got " + std::to_string(capacity) +
                             " and " + std::to_string(dim));
    }

    void FeatureQueue::push(const at::Tensor &features)
    {
        if (features.dim() != 2 || features.size(1) != dim_)
            throw InputError("FeatureQueue: features must be [n, " + std::to_string(dim_) + "]");
        at::NoGradGuard no_grad;
        at::Tensor rows = features.detach();
        if (rows.size(0) > capacity_)
            rows = rows.slice(0, rows.size(0) - capacity_);
        const int64_t n = rows.size(0);
        if (n == 0)
            return;
        if (!storage_.defined() || storage_.device() != rows.device() || storage_.scalar_type() != rows.scalar_type())
        {
            const at::Tensor old = contents();
            storage_ = at::zeros({capacity_, dim_}, rows.options());
            size_ = 0;
            next_ = 0;
            if (old.size(0) > 0)
                push(old.to(rows.options()));
        }
        const int64_t first = std::min(n, capacity_ - next_);
        storage_.slice(0, next_, next_ + first).copy_(rows.slice(0, 0, first));
        if (first < n)
            storage_.slice(0, 0, n - first).copy_(rows.slice(0, first));
        next_ = (next_ + n) % capacity_;
        size_ = std::min(capacity_, size_ + n);
    }

    at::Tensor FeatureQueue::contents() const
    {
        if (!storage_.defined())
            return at::zeros({0, dim_});
        if (size_ < capacity_)
            return storage_.slice(0, 0, size_).clone();
        return at::cat({storage_.slice(0, next_), storage_.slice(0, 0, next_)}, 0);
    }

    void FeatureQueue::clear()
    {
        size_ = 0;
        next_ = 0;
    }
}  // namespace trav::learning
