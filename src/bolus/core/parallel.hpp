// The one place where bolus threads its loops: OpenMP over particles.
#pragma once

#include <omp.h>
#include <array>
#include <cstddef>

namespace bolus {

// Calls body(i) for i in [0, n) across the OpenMP threads. Static schedule: the particles are
// spatially sorted, so equal index ranges carry nearly equal work and stay cache-local.
template <class Body>
void parallel_for(std::size_t n, Body&& body) {
    const long long count = static_cast<long long>(n);
#pragma omp parallel for schedule(static)
    for (long long i = 0; i < count; ++i) body(static_cast<std::size_t>(i));
}

// parallel_for with the thread's number, body(i, thread), for sums a thread keeps apart: the
// same particles go to the same thread every call (static schedule), so such sums, added in
// thread order, are the same from one run to the next at the same thread count.
template <class Body>
void parallel_for_each_thread(std::size_t n, Body&& body) {
    const long long count = static_cast<long long>(n);
#pragma omp parallel
    {
        const int thread = omp_get_thread_num();
#pragma omp for schedule(static)
        for (long long i = 0; i < count; ++i) body(static_cast<std::size_t>(i), thread);
    }
}

// Sums value(i) over i in [0, n) in parallel.
template <class Value>
double parallel_sum(std::size_t n, Value&& value) {
    const long long count = static_cast<long long>(n);
    double total = 0;
#pragma omp parallel for schedule(static) reduction(+ : total)
    for (long long i = 0; i < count; ++i) total += value(static_cast<std::size_t>(i));
    return total;
}

// Maximum of value(i) over i in [0, n), or `init` when n is 0.
template <class Value>
double parallel_max(std::size_t n, double init, Value&& value) {
    const long long count = static_cast<long long>(n);
    double best = init;
#pragma omp parallel for schedule(static) reduction(max : best)
    for (long long i = 0; i < count; ++i) {
        const double v = value(static_cast<std::size_t>(i));
        if (v > best) best = v;
    }
    return best;
}

// Element-wise maxima of value(i), an array of N, over i in [0, n): several reductions in one
// pass over the particles (each element is `init`'s when n is 0).
template <std::size_t N, class Value>
std::array<double, N> parallel_max_each(std::size_t n, std::array<double, N> init, Value&& value) {
    const long long count = static_cast<long long>(n);
    double best[N];
    for (std::size_t k = 0; k < N; ++k) best[k] = init[k];
#pragma omp parallel for schedule(static) reduction(max : best[:N])
    for (long long i = 0; i < count; ++i) {
        const std::array<double, N> v = value(static_cast<std::size_t>(i));
        for (std::size_t k = 0; k < N; ++k)
            if (v[k] > best[k]) best[k] = v[k];
    }
    std::array<double, N> out;
    for (std::size_t k = 0; k < N; ++k) out[k] = best[k];
    return out;
}

// Where thread t of `threads` starts when [0, n) is cut into ranges of about equal work, for
// loops whose items cost unequal amounts (a particle's pair count): cost_before(i) is the work
// of [0, i), non-decreasing in i. Thread t takes [balanced_split(t), balanced_split(t + 1)).
// The cut depends only on the costs, so a run's sums are the same at the same thread count.
template <class CostBefore>
std::size_t balanced_split(std::size_t t, std::size_t threads, std::size_t n,
                           CostBefore&& cost_before) {
    if (t == 0) return 0;
    if (t >= threads) return n;
    const double goal = cost_before(n) * static_cast<double>(t) / static_cast<double>(threads);
    std::size_t lo = 0, hi = n;  // the first i with cost_before(i) >= goal lies in [lo, hi]
    while (lo < hi) {
        const std::size_t mid = lo + (hi - lo) / 2;
        if (cost_before(mid) < goal)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo;
}

// parallel_for over items of unequal cost (cost_before as for balanced_split): each thread
// takes one index range of about equal work. Where neighbouring items read the same data (a
// particle's partners are near it in the sorted order) a range keeps that data in one core's
// cache; chunks handed out in turn (a dynamic schedule) make both cores fetch it.
template <class CostBefore, class Body>
void parallel_for_balanced(std::size_t n, CostBefore&& cost_before, Body&& body) {
#pragma omp parallel
    {
        const std::size_t team = static_cast<std::size_t>(omp_get_num_threads());
        const std::size_t t = static_cast<std::size_t>(omp_get_thread_num());
        const std::size_t first = balanced_split(t, team, n, cost_before);
        const std::size_t last = balanced_split(t + 1, team, n, cost_before);
        for (std::size_t i = first; i < last; ++i) body(i);
    }
}

inline int thread_count() {
    return omp_get_max_threads();
}
inline void set_thread_count(int n) {
    if (n > 0) omp_set_num_threads(n);
}

}  // namespace bolus
