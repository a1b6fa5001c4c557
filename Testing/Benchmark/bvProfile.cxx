// SPDX-License-Identifier: BSD-3-Clause
/**
 * BezierVolumeProfile: the profiling harness of Documentation/benchmark/profile-log.md. Renders
 * one of the benchmark's scenes (bv_contenders.py: a PLOT3D dataset or a built-in grid, the
 * paper's hue ramp, a linear opacity ramp to 0.5, unit distance diagonal / 20, the camera from
 * (-1, -0.6, 0.8) diagonals off the centre) through vtkBezierVolumeMapper::RenderImage, without
 * a window, for a few frames, each after a 1 degree turn, and prints each frame's time and
 * render statistics. Run it under callgrind or perf to profile the renderer alone, or old and
 * new builds in turn to time a change (this VM's speed drifts by 10-40%).
 *
 *   BezierVolumeProfile [--scene bluntfin|comb|post|warpedN|torusN] [--frames N] [--threads T]
 *     [--size PIXELS] [--trilinear] [--per-layer] [--reference] [--step-scale F]
 *     [--data-dir DIR] [--out image.raw] [--check]
 *
 * --out writes the last frame's premultiplied float RGBA (rows bottom up). Exits 1 when a
 * frame fails, and with --check also when a frame composited nothing; 2 on bad arguments; 125
 * when a PLOT3D dataset is not found (a test's skip). --data-dir defaults to
 * $BEZIERVOLUME_DATA_DIR, else the ../shared/data the build was configured with. Scenes:
 * warpedN (N^3 cells, N <= 256), torusN (N cells, "torus" the paper's 3).
 */
#include "vtkBezierVolumeMapper.h"
#include "vtkBezierVolumeSource.h"

#include "vtkCamera.h"
#include "vtkDataArray.h"
#include "vtkFloatArray.h"
#include "vtkMatrix4x4.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkMultiBlockPLOT3DReader.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkRenderer.h"
#include "vtkSmartPointer.h"
#include "vtkStructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include "bvMapperTestUtilities.h" // HueRampProperty, shared with the mapper's tests

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#ifndef BEZIERVOLUME_DATA_DIR
#define BEZIERVOLUME_DATA_DIR "../shared/data"
#endif

namespace
{
struct Options
{
  std::string Scene = "warped32";
  int Frames = 3;
  int Threads = 0;
  int Size = 512;
  bool Trilinear = false;
  bool PerLayer = false;
  bool Reference = false;
  bool Check = false;
  double StepScale = 1.0;
  std::string DataDir = BEZIERVOLUME_DATA_DIR;
  std::string Out;
};

int Usage(const char* why)
{
  std::fprintf(stderr,
    "%s\nusage: BezierVolumeProfile [--scene bluntfin|comb|post|warpedN|torusN] [--frames N]\n"
    "  [--threads T] [--size PIXELS] [--trilinear] [--per-layer] [--reference]\n"
    "  [--step-scale F] [--data-dir DIR] [--out image.raw] [--check]\n",
    why);
  return 2;
}

/// A whole argument as an integer in [lo, hi] or a positive finite number: false otherwise.
bool ToInt(const char* text, int lo, int hi, int& out)
{
  if (!text || !*text)
    return false;
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(text, &end, 10);
  if (errno != 0 || *end != '\0' || v < lo || v > hi)
    return false;
  out = static_cast<int>(v);
  return true;
}
bool ToPositive(const char* text, double& out)
{
  if (!text || !*text)
    return false;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text, &end);
  if (errno != 0 || *end != '\0' || !(v > 0.0) || !std::isfinite(v))
    return false;
  out = v;
  return true;
}

bool Parse(int argc, char* argv[], Options& o)
{
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    const char* v = i + 1 < argc ? argv[i + 1] : nullptr;
    bool ok = true;
    if (a == "--trilinear")
      o.Trilinear = true;
    else if (a == "--per-layer")
      o.PerLayer = true;
    else if (a == "--reference")
      o.Reference = true;
    else if (a == "--check")
      o.Check = true;
    else if (!v)
      return false;
    else
    {
      ++i; // the options below take a value
      if (a == "--scene")
        o.Scene = v;
      else if (a == "--data-dir")
        o.DataDir = v;
      else if (a == "--out")
        o.Out = v;
      else if (a == "--frames")
        ok = ToInt(v, 1, 10000, o.Frames);
      else if (a == "--threads")
        ok = ToInt(v, 0, 256, o.Threads);
      else if (a == "--size")
        ok = ToInt(v, 1, 8192, o.Size);
      else if (a == "--step-scale")
        ok = ToPositive(v, o.StepScale);
      else
        ok = false;
    }
    if (!ok)
      return false;
  }
  return true;
}

/// The scene's grid with its scalars active; null (with a message) where it cannot be made.
vtkSmartPointer<vtkStructuredGrid> LoadGrid(const Options& o, bool& missing)
{
  missing = false;
  const std::string& s = o.Scene;
  if (s == "bluntfin" || s == "comb" || s == "post")
  {
    const std::string xyz = o.DataDir + "/" + s + "xyz.bin", q = o.DataDir + "/" + s + "q.bin";
    if (!std::ifstream(xyz).good() || !std::ifstream(q).good())
    {
      std::fprintf(stderr, "%s or %s not found: skipped\n", xyz.c_str(), q.c_str());
      missing = true;
      return nullptr;
    }
    vtkNew<vtkMultiBlockPLOT3DReader> reader;
    reader->SetXYZFileName(xyz.c_str());
    reader->SetQFileName(q.c_str());
    reader->SetScalarFunctionNumber(100);
    reader->Update();
    vtkSmartPointer<vtkStructuredGrid> grid =
      vtkStructuredGrid::SafeDownCast(reader->GetOutput()->GetBlock(0));
    if (grid && grid->GetPointData()->HasArray("Density"))
    {
      grid->GetPointData()->SetActiveScalars("Density");
      return grid;
    }
    std::fprintf(stderr, "%s: no structured grid with Density\n", xyz.c_str());
    return nullptr;
  }
  const bool warped = s.rfind("warped", 0) == 0, torus = s.rfind("torus", 0) == 0;
  const std::string n = warped ? s.substr(6) : (torus ? s.substr(5) : std::string());
  const int cells = n.empty() ? (torus ? 3 : 0) : std::atoi(n.c_str());
  if (!(warped || torus) || cells < 1 || cells > 256)
  {
    std::fprintf(stderr, "unknown scene %s\n", s.c_str());
    return nullptr;
  }
  vtkNew<vtkBezierVolumeSource> source;
  if (warped)
  {
    source->SetShapeToWarpedGrid();
    source->SetDimensions(cells + 1, cells + 1, cells + 1);
  }
  else
  {
    source->SetShapeToTorus();
    source->SetDimensions(2, 2, cells + 1);
  }
  source->Update();
  vtkSmartPointer<vtkStructuredGrid> grid = source->GetOutput();
  grid->GetPointData()->SetActiveScalars("Scalars");
  return grid;
}
} // namespace

int main(int argc, char* argv[])
{
  Options o;
  if (const char* dir = std::getenv("BEZIERVOLUME_DATA_DIR"))
    o.DataDir = dir; // as the tests set it; --data-dir overrides
  if (!Parse(argc, argv, o))
    return Usage("bad arguments");
  bool missing = false;
  vtkSmartPointer<vtkStructuredGrid> grid = LoadGrid(o, missing);
  if (!grid)
    return missing ? 125 : 1;

  double range[2], b[6];
  grid->GetPointData()->GetScalars()->GetRange(range);
  grid->GetBounds(b);
  const double d = std::sqrt(
    (b[1] - b[0]) * (b[1] - b[0]) + (b[3] - b[2]) * (b[3] - b[2]) + (b[5] - b[4]) * (b[5] - b[4]));
  // The benchmark's transfer function (bv_contenders.make_property): the paper's hue ramp,
  // opacity 0 -> 0.5, unit distance diagonal / 20.
  vtkSmartPointer<vtkVolumeProperty> property = HueRampProperty(range[0], range[1], 0.5, d / 20.0);

  vtkNew<vtkBezierVolumeMapper> mapper;
  mapper->SetInputData(grid);
  if (o.Trilinear)
    mapper->SetInterpolationModeToTrilinear();
  if (o.PerLayer)
    mapper->SetOpacityModeToPerLayer();
  if (o.Reference)
    mapper->SetRenderMethodToReference();
  mapper->SetStepScale(o.StepScale);
  mapper->SetNumberOfThreads(o.Threads);
  mapper->AutoAdjustSampleDistancesOff();

  // The benchmark's camera (bv_contenders.place_camera), reset to fit a square view.
  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  volume->SetProperty(property);
  vtkNew<vtkRenderer> renderer;
  renderer->AddVolume(volume);
  vtkCamera* camera = renderer->GetActiveCamera();
  const double c[3] = { (b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2 };
  camera->SetFocalPoint(c[0], c[1], c[2]);
  camera->SetPosition(c[0] - d, c[1] - 0.6 * d, c[2] + 0.8 * d);
  camera->SetViewUp(0, 0, 1);
  renderer->ResetCamera();

  std::printf("scene %s, %lld cells, %dx%d, %s, %s, step scale %g, threads %d\n", o.Scene.c_str(),
    static_cast<long long>(grid->GetNumberOfCells()), o.Size, o.Size,
    o.Trilinear ? "trilinear" : "tricubic", o.PerLayer ? "per-layer" : "physical",
    mapper->GetStepScale(), mapper->GetNumberOfThreads());
  vtkNew<vtkFloatArray> rgba;
  bool failed = false, empty = false, lastRendered = false;
  for (int f = 0; f < o.Frames; ++f)
  {
    if (f > 0)
      camera->Azimuth(1.0);
    const auto t0 = std::chrono::steady_clock::now();
    lastRendered =
      mapper->RenderImage(property, camera->GetModelViewTransformMatrix(),
        camera->GetProjectionTransformMatrix(1.0, -1, 1), o.Size, o.Size, rgba, nullptr) == 1;
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!lastRendered)
    {
      std::printf("frame %d failed\n", f);
      failed = true;
      continue;
    }
    std::printf("frame %d %.4f s (setup %.1f, sort %.1f, composite %.1f ms) cells rendered %lld "
                "culled %lld transparent %lld, samples %lld, segments %lld\n",
      f, s, mapper->GetSetupTime(), mapper->GetSortTime(), mapper->GetCompositeTime(),
      static_cast<long long>(mapper->GetNumberOfCellsRendered()),
      static_cast<long long>(mapper->GetNumberOfCellsCulled()),
      static_cast<long long>(mapper->GetNumberOfCellsTransparent()),
      static_cast<long long>(mapper->GetNumberOfSamples()),
      static_cast<long long>(mapper->GetNumberOfSegmentsComposited()));
    empty = empty || (!o.Reference && mapper->GetNumberOfSegmentsComposited() == 0);
  }
  const vtkIdType values = static_cast<vtkIdType>(4) * o.Size * o.Size;
  if (!o.Out.empty())
  {
    if (!lastRendered || rgba->GetNumberOfValues() != values)
    {
      std::fprintf(stderr, "the last frame failed: %s not written\n", o.Out.c_str());
      return 1;
    }
    std::ofstream out(o.Out, std::ios::binary);
    out.write(reinterpret_cast<const char*>(rgba->GetPointer(0)),
      static_cast<std::streamsize>(sizeof(float)) * values);
    if (!out)
    {
      std::fprintf(stderr, "cannot write %s\n", o.Out.c_str());
      return 1;
    }
  }
  if (failed)
    return 1;
  if (o.Check && empty)
  {
    std::fprintf(stderr, "a frame composited nothing\n");
    return 1;
  }
  return 0;
}
