// SPDX-License-Identifier: BSD-3-Clause
// Shared scene set-up of the mapper's regression tests.
#ifndef bvMapperTestUtilities_h
#define bvMapperTestUtilities_h

#include "vtkBezierVolumeMapper.h"
#include "vtkColorTransferFunction.h"
#include "vtkCommand.h"
#include "vtkFloatArray.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkSmartPointer.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

/// The paper's hue ramp (blue low -> red high) and a linear opacity ramp over [lo, hi].
inline vtkSmartPointer<vtkVolumeProperty> HueRampProperty(
  double lo, double hi, double maxOpacity, double unitDistance)
{
  vtkNew<vtkColorTransferFunction> color;
  color->SetColorSpaceToHSV();
  color->HSVWrapOff();
  color->AddHSVPoint(lo, 0.6667, 1.0, 1.0);
  color->AddHSVPoint(hi, 0.0, 1.0, 1.0);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(lo, 0.0);
  opacity->AddPoint(hi, maxOpacity);
  auto property = vtkSmartPointer<vtkVolumeProperty>::New();
  property->SetColor(color);
  property->SetScalarOpacity(opacity);
  property->SetScalarOpacityUnitDistance(unitDistance);
  property->SetInterpolationTypeToLinear();
  return property;
}

/// Collects the error and warning messages of the objects it observes.
class Messages : public vtkCommand
{
public:
  static Messages* New() { return new Messages; }
  void Execute(vtkObject*, unsigned long event, void* data) override
  {
    const std::string text = data ? static_cast<const char*>(data) : "";
    (event == vtkCommand::ErrorEvent ? this->Errors : this->Warnings) += text + "\n";
  }
  bool Error(const char* s) const { return this->Errors.find(s) != std::string::npos; }
  bool Warning(const char* s) const { return this->Warnings.find(s) != std::string::npos; }
  void Clear() { this->Errors.clear(), this->Warnings.clear(); }
  std::string Errors, Warnings;
};

/// A mapper of input; its errors and warnings go to messages if given (and are then not
/// printed).
inline vtkSmartPointer<vtkBezierVolumeMapper> Mapper(
  vtkDataObject* input, Messages* messages = nullptr)
{
  auto mapper = vtkSmartPointer<vtkBezierVolumeMapper>::New();
  mapper->SetInputDataObject(input);
  if (messages)
  {
    mapper->AddObserver(vtkCommand::ErrorEvent, messages);
    mapper->AddObserver(vtkCommand::WarningEvent, messages);
  }
  return mapper;
}

/// Failed checks of this test process.
inline int& MapperTestFailures()
{
  static int failures = 0;
  return failures;
}

/// printf-style check: reports file, line and message, counts the failure, goes on.
#define BVM_CHECK(cond, ...)                                                                       \
  do                                                                                               \
  {                                                                                                \
    if (!(cond))                                                                                   \
    {                                                                                              \
      std::fprintf(stderr, "%s:%d: ", __FILE__, __LINE__);                                         \
      std::fprintf(stderr, __VA_ARGS__);                                                           \
      std::fprintf(stderr, "\n");                                                                  \
      ++MapperTestFailures();                                                                      \
    }                                                                                              \
  } while (0)

/// PSNR (dB, peak 1) of the RGB channels of two premultiplied RGBA images (i.e. over black, as
/// a window shows them); the largest channel difference in maxError if given.
inline double RgbPsnr(vtkFloatArray* a, vtkFloatArray* b, double* maxError = nullptr)
{
  double se = 0.0, worst = 0.0;
  const vtkIdType n = a->GetNumberOfTuples();
  for (vtkIdType i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k)
    {
      const double e = a->GetValue(4 * i + k) - b->GetValue(4 * i + k);
      se += e * e;
      worst = std::max(worst, std::fabs(e));
    }
  if (maxError)
    *maxError = worst;
  const double mse = se / (3.0 * std::max<vtkIdType>(n, 1));
  return mse > 0.0 ? 10.0 * std::log10(1.0 / mse) : 99.0;
}

#endif
