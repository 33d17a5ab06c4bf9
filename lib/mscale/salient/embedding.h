// Feature space (seed 001 §4.1): classical multidimensional scaling of a distance matrix to
// 2-D (Matlab's cmdscale) and k-means of the embedded points (Matlab's kmeans), with the
// number of classes by Pham, Dimov and Nguyen's f(K) (REFERENCE §e).
#pragma once
#include <cstddef>
#include <array>
#include <cstdint>
#include <vector>

namespace mscale::salient {

/// Torgerson's classical MDS: B = -1/2 J D^2 J (J = I - 11^T/n), X = the top two eigenvectors
/// scaled by the square roots of their (clamped non-negative) eigenvalues. `distance`: n x n,
/// row-major, symmetric. Each axis' sign is fixed so that its largest |coordinate| is positive.
std::vector<std::array<double, 2>> classicalMds(const std::vector<double>& distance, size_t n);

struct Clustering {
  size_t k = 1;
  std::vector<uint32_t> label;  // per point, in [0, k)
  std::vector<double> pham;     // f(K) for K = 1..kMax (REFERENCE §e, N_d = 2)
};

/// Lloyd's k-means from k-means++ seeds (a fixed generator seed; the best of `restarts` by
/// distortion) for K = 1..kMax; K is Pham's choice: the smallest K attaining the minimum of f(K)
/// among values below 0.85, else 1. Deterministic.
Clustering kMeansPham(const std::vector<std::array<double, 2>>& points, size_t kMax = 8, size_t restarts = 10);

}  // namespace mscale::salient
