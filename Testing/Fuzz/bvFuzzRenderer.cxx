// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target: random small curvilinear grids (coordinates and data, with NaN, infinities,
// blanked points, degenerate and inverted cells), random cameras (inside the volume, parallel,
// extreme zoom) and random mapper settings through vtkStructuredGridToBezierHexahedra and the
// window-free renderer (vtkBezierVolumeMapper::RenderImage, forward differences and, on tiny
// images, the reference). Beyond the sanitizers it checks that every output pixel is finite,
// premultiplied and within [0, 1]: a violation aborts, and libFuzzer keeps the input.
//
//   bvFuzzRenderer -max_total_time=60 corpus/      (explore)
//   bvFuzzRenderer regressions/*                   (replay the inputs that once failed)
#include "vtkBezierVolumeMapper.h"
#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkDoubleArray.h"
#include "vtkFloatArray.h"
#include "vtkNew.h"
#include "vtkObject.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkStructuredGrid.h"
#include "vtkStructuredGridToBezierHexahedra.h"
#include "vtkUnsignedCharArray.h"
#include "vtkVolumeProperty.h"

#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

namespace
{
double Special(FuzzedDataProvider& in, double value)
{
  switch (in.ConsumeIntegralInRange<int>(0, 40))
  {
    case 0:
      return std::numeric_limits<double>::quiet_NaN();
    case 1:
      return std::numeric_limits<double>::infinity();
    case 2:
      return -std::numeric_limits<double>::infinity();
    case 3:
      return 1e300;
    case 4:
      return 0.0;
    default:
      return value;
  }
}

void Check(vtkFloatArray* rgba, const char* what)
{
  for (vtkIdType i = 0; i < rgba->GetNumberOfTuples(); ++i)
  {
    const float* p = rgba->GetPointer(4 * i);
    bool ok = true;
    for (int k = 0; k < 4; ++k)
      ok = ok && std::isfinite(p[k]) && p[k] >= 0.f && p[k] <= 1.0001f;
    ok = ok && p[0] <= p[3] + 1e-4f && p[1] <= p[3] + 1e-4f && p[2] <= p[3] + 1e-4f;
    if (!ok)
    {
      std::fprintf(stderr, "%s: pixel %lld = (%g, %g, %g, %g) not premultiplied in [0, 1]\n", what,
        static_cast<long long>(i), p[0], p[1], p[2], p[3]);
      std::abort();
    }
  }
}
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
  vtkObject::GlobalWarningDisplayOff();
  FuzzedDataProvider in(data, size);
  int dims[3];
  for (int& d : dims)
    d = in.ConsumeIntegralInRange<int>(1, 4);
  vtkNew<vtkStructuredGrid> grid;
  grid->SetDimensions(dims);
  vtkNew<vtkPoints> points;
  vtkNew<vtkDoubleArray> scalars;
  scalars->SetName("Scalars");
  const double jitter = in.ConsumeProbability<double>() * 0.8;
  for (int k = 0; k < dims[2]; ++k)
    for (int j = 0; j < dims[1]; ++j)
      for (int i = 0; i < dims[0]; ++i)
      {
        double x[3] = { double(i), double(j), double(k) };
        for (double& c : x)
          c = Special(in, c + jitter * (in.ConsumeProbability<double>() - 0.5));
        points->InsertNextPoint(x);
        scalars->InsertNextValue(Special(in, in.ConsumeProbability<double>()));
      }
  grid->SetPoints(points);
  grid->GetPointData()->SetScalars(scalars);
  if (in.ConsumeBool())
    grid->BlankPoint(in.ConsumeIntegralInRange<vtkIdType>(0, grid->GetNumberOfPoints() - 1));

  vtkNew<vtkColorTransferFunction> color;
  color->AddRGBPoint(0.0, 0.0, 0.0, 1.0);
  color->AddRGBPoint(1.0, 1.0, 0.0, 0.0);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(0.0, 0.0);
  opacity->AddPoint(in.ConsumeProbability<double>(), in.ConsumeProbability<double>());
  opacity->AddPoint(1.0, in.ConsumeBool() ? 1.0 : 0.5);
  vtkNew<vtkVolumeProperty> property;
  property->SetColor(color);
  property->SetScalarOpacity(opacity);
  property->SetScalarOpacityUnitDistance(in.ConsumeFloatingPointInRange<double>(1e-3, 10.0));

  vtkNew<vtkCamera> camera;
  const double range = in.ConsumeBool() ? 8.0 : 1.5; // 1.5: often inside the volume
  camera->SetPosition(in.ConsumeFloatingPointInRange<double>(-range, range),
    in.ConsumeFloatingPointInRange<double>(-range, range),
    in.ConsumeFloatingPointInRange<double>(-range, range));
  camera->SetFocalPoint(1.0, 1.0, 1.0);
  camera->SetViewUp(in.ConsumeProbability<double>(), 1.0, in.ConsumeProbability<double>());
  camera->SetViewAngle(in.ConsumeFloatingPointInRange<double>(0.5, 120.0));
  camera->SetParallelProjection(in.ConsumeBool());
  camera->SetParallelScale(in.ConsumeFloatingPointInRange<double>(0.01, 5.0));
  camera->SetClippingRange(in.ConsumeFloatingPointInRange<double>(1e-3, 1.0), 30.0);

  vtkNew<vtkStructuredGridToBezierHexahedra> filter;
  filter->SetInputData(grid);
  filter->SetTension(in.ConsumeFloatingPointInRange<double>(0.0, 2.0));
  filter->SetUseMonotoneLimiter(in.ConsumeBool());
  const bool reference = in.ConsumeIntegralInRange<int>(0, 7) == 0;
  const int width =
    reference ? in.ConsumeIntegralInRange<int>(1, 6) : in.ConsumeIntegralInRange<int>(1, 40);
  const int height =
    reference ? in.ConsumeIntegralInRange<int>(1, 6) : in.ConsumeIntegralInRange<int>(1, 40);
  const int interpolation = in.ConsumeIntegralInRange<int>(0, 1);
  const int opacityMode = in.ConsumeIntegralInRange<int>(0, 2);
  const int sortMode = in.ConsumeIntegralInRange<int>(0, 1);
  const double stepScale = in.ConsumeFloatingPointInRange<double>(0.05, 2.0);

  for (int input = 0; input < 2; ++input)
  {
    vtkNew<vtkBezierVolumeMapper> mapper;
    if (input == 0)
      mapper->SetInputData(grid);
    else
      mapper->SetInputConnection(filter->GetOutputPort());
    mapper->SetNumberOfThreads(1);
    mapper->SetInterpolationMode(interpolation);
    mapper->SetOpacityMode(opacityMode);
    mapper->SetSortMode(sortMode);
    mapper->SetStepScale(stepScale);
    mapper->SetMaximumStepsPerAxis(32);
    if (reference)
      mapper->SetRenderMethodToReference();
    vtkNew<vtkFloatArray> rgba, depth;
    const double aspect = static_cast<double>(width) / height;
    mapper->RenderImage(property, camera->GetModelViewTransformMatrix(),
      camera->GetProjectionTransformMatrix(aspect, -1, 1), width, height, rgba, depth);
    Check(rgba, input == 0 ? "structured input" : "Bezier cells");
  }
  return 0;
}
