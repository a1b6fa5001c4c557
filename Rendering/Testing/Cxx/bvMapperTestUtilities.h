// SPDX-License-Identifier: BSD-3-Clause
// Shared scene set-up of the mapper's regression tests.
#ifndef bvMapperTestUtilities_h
#define bvMapperTestUtilities_h

#include "vtkColorTransferFunction.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkSmartPointer.h"
#include "vtkVolumeProperty.h"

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

#endif
