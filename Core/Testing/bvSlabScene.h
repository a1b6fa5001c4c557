// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file bvSlabScene.h
 * @brief The warped slab the renderer-core tests share (its nodes and the camera above it) and
 * the comparison of two rendered frames.
 */
#ifndef bvSlabScene_h
#define bvSlabScene_h

#include "bvCellRenderer.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>

namespace bvtest
{
constexpr double SlabL = 0.8; ///< thickness
constexpr int SlabN = 5;      ///< nodes per axis
constexpr double Fovy = 25.0, EyeZ = 3.0;

/// Geometry (ch 0-2) of node (i, j, k) of the slab: x, y in [0, 1] warped in-plane, z in
/// [0, L] with non-uniform layers whose spacing varies across the slab; top and bottom planar.
inline double SlabNode(int i, int j, int k, int ch)
{
  const double s = double(i) / (SlabN - 1), t = double(j) / (SlabN - 1),
               r = double(k) / (SlabN - 1);
  switch (ch)
  {
    case 0:
      return s + 0.04 * std::sin(2 * M_PI * t);
    case 1:
      return t + 0.04 * std::sin(2 * M_PI * s);
    default:
      return SlabL * (r + 0.12 * std::sin(M_PI * r) * std::sin(2 * M_PI * s + 1.0) * (1 + t));
  }
}

/// The camera above the slab's centre, looking down (y up in the image); fovy in degrees.
inline void SetupTopCamera(bv::Frame& frame, int size, bool parallel, double fovy = Fovy)
{
  const glm::dvec3 eye(0.5, 0.5, EyeZ), centre(0.5, 0.5, 0.0);
  const glm::dmat4 view = glm::lookAt(eye, centre, glm::dvec3(0, 1, 0));
  const glm::dmat4 proj = parallel ? glm::ortho(-0.6, 0.6, -0.6, 0.6, 0.5, 5.0)
                                   : glm::perspective(glm::radians(fovy), 1.0, 0.5, 5.0);
  frame.Setup(size, size, view, proj);
}

/// PSNR (dB, peak 1) of the RGB of two frames of the same size (premultiplied: over black, as
/// a window shows them); the largest channel difference per pixel is passed to each(e).
template <typename PerPixel>
double FramePsnr(const bv::Frame& a, const bv::Frame& b, PerPixel&& each)
{
  double se = 0.0;
  for (size_t i = 0; i < a.Color.size(); ++i)
  {
    double e = 0.0;
    for (int k = 0; k < 3; ++k)
    {
      const double d = (&a.Color[i].R)[k] - (&b.Color[i].R)[k];
      se += d * d;
      e = std::max(e, std::fabs(d));
    }
    each(e);
  }
  return 10.0 * std::log10(3.0 * a.Color.size() / std::max(se, 1e-20));
}
} // namespace bvtest

#endif
