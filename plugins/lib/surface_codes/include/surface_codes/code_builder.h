#pragma once
// Hierarchical surface codes (ZebraPose): the surface points are split in two equal halves by balanced 2-means, each
// half again, and so on for `levels` levels. A point's class is the sequence of halves it fell in, most significant
// bit first: bit (levels - 1 - l) of the class is the side taken at level l (0 = the half nearer the first centre).

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace pushflow::surface_codes {

struct CodeBuildOptions {
  int levels = 16;          // bits per code; 2^levels classes
  int max_iterations = 20;  // 2-means refinements per split (each split usually settles in a few)
};

// Splits `count` points (indices into `points`, reordered in place) so that the first count / 2 are the half nearer
// centre 0 and the rest the half nearer centre 1, by balanced 2-means: for two fixed centres the balanced assignment
// is a median cut along the line joining them, so each iteration is one projection and one nth_element. Starts from a
// median cut along the principal axis. Ties are broken by index, so the result is deterministic.
void split_balanced_two_means(const std::vector<Eigen::Vector3f>& points, uint32_t* indices, size_t count,
                              int max_iterations);

// The class (0 .. 2^levels - 1) of every point. Leaf classes hold floor or ceil of N / 2^levels points; with fewer
// points than classes, some classes are empty.
std::vector<uint32_t> assign_surface_codes(const std::vector<Eigen::Vector3f>& points,
                                           const CodeBuildOptions& options);

}  // namespace pushflow::surface_codes
