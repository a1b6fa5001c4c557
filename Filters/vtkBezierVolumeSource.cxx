// SPDX-License-Identifier: BSD-3-Clause
#include "vtkBezierVolumeSource.h"

#include "vtkDoubleArray.h"
#include "vtkExtentTranslator.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMath.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkStructuredGrid.h"

#include <algorithm>
#include <cmath>

vtkStandardNewMacro(vtkBezierVolumeSource);

namespace
{
constexpr double TorusMajorRadius = 2.0;
constexpr double TorusHalfWidth = 0.5;
constexpr double TorusSweep = 1.5 * vtkMath::Pi();
}

//------------------------------------------------------------------------------
vtkBezierVolumeSource::vtkBezierVolumeSource()
  : Shape(TORUS)
  , Dimensions{ 2, 2, 4 }
  , WarpAmplitude(0.12)
{
  this->SetNumberOfInputPorts(0);
}

//------------------------------------------------------------------------------
void vtkBezierVolumeSource::SetDimensions(int i, int j, int k)
{
  const int d[3] = { std::min(std::max(i, 2), 1024), std::min(std::max(j, 2), 1024),
    std::min(std::max(k, 2), 1024) };
  if (d[0] != this->Dimensions[0] || d[1] != this->Dimensions[1] || d[2] != this->Dimensions[2])
  {
    std::copy(d, d + 3, this->Dimensions);
    this->Modified();
  }
}

//------------------------------------------------------------------------------
double vtkBezierVolumeSource::EvaluateScalar(const double x[3]) const
{
  if (this->Shape == TORUS)
  {
    double theta = std::atan2(x[1], x[0]);
    if (theta < -0.25 * vtkMath::Pi())
    {
      theta += 2.0 * vtkMath::Pi();
    }
    const double r = std::sqrt(x[0] * x[0] + x[1] * x[1]);
    const double s = (r - TorusMajorRadius) / TorusHalfWidth;
    const double t = x[2] / TorusHalfWidth;
    return theta / TorusSweep + 0.25 * s * t;
  }
  const double dx = x[0] - 0.55, dy = x[1] - 0.45, dz = x[2] - 0.5;
  return std::exp(-(dx * dx + dy * dy + dz * dz) / 0.06) + 0.3 * x[0] + 0.2 * x[2];
}

//------------------------------------------------------------------------------
int vtkBezierVolumeSource::RequestInformation(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  int extent[6] = { 0, this->Dimensions[0] - 1, 0, this->Dimensions[1] - 1, 0,
    this->Dimensions[2] - 1 };
  outInfo->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent, 6);
  outInfo->Set(CAN_PRODUCE_SUB_EXTENT(), 1);
  return 1;
}

//------------------------------------------------------------------------------
int vtkBezierVolumeSource::RequestData(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  vtkStructuredGrid* output = vtkStructuredGrid::GetData(outInfo);
  int ext[6];
  outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT(), ext);
  output->SetExtent(ext);

  const vtkIdType n =
    static_cast<vtkIdType>(ext[1] - ext[0] + 1) * (ext[3] - ext[2] + 1) * (ext[5] - ext[4] + 1);
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(n);
  vtkNew<vtkDoubleArray> scalars;
  scalars->SetName("Scalars");
  scalars->SetNumberOfTuples(n);
  vtkNew<vtkDoubleArray> velocity;
  velocity->SetName("Velocity");
  velocity->SetNumberOfComponents(3);
  velocity->SetNumberOfTuples(n);

  const double ni = std::max(this->Dimensions[0] - 1, 1);
  const double nj = std::max(this->Dimensions[1] - 1, 1);
  const double nk = std::max(this->Dimensions[2] - 1, 1);
  const double a = this->WarpAmplitude;
  const double pi = vtkMath::Pi();
  vtkIdType id = 0;
  for (int k = ext[4]; k <= ext[5]; ++k)
  {
    for (int j = ext[2]; j <= ext[3]; ++j)
    {
      for (int i = ext[0]; i <= ext[1]; ++i, ++id)
      {
        const double u = i / ni, v = j / nj, w = k / nk;
        double x[3];
        if (this->Shape == TORUS)
        {
          const double r = TorusMajorRadius + TorusHalfWidth * (2.0 * u - 1.0);
          const double theta = TorusSweep * w;
          x[0] = r * std::cos(theta);
          x[1] = r * std::sin(theta);
          x[2] = TorusHalfWidth * (2.0 * v - 1.0);
        }
        else
        {
          x[0] = u + a * std::sin(pi * v) * std::sin(2.0 * pi * w);
          x[1] = v + a * std::sin(pi * w) * std::sin(2.0 * pi * u);
          x[2] = w + a * std::sin(pi * u) * std::sin(2.0 * pi * v);
        }
        points->SetPoint(id, x);
        scalars->SetValue(id, this->EvaluateScalar(x));
        const double vel[3] = { -x[1], x[0], 0.25 * x[2] };
        velocity->SetTypedTuple(id, vel);
      }
    }
    this->UpdateProgress(static_cast<double>(k - ext[4] + 1) / (ext[5] - ext[4] + 1));
  }
  output->SetPoints(points);
  output->GetPointData()->SetScalars(scalars);
  output->GetPointData()->AddArray(velocity);

  // A piece requested with ghost levels: mark the layers beyond the piece's own extent.
  const int ghosts =
    outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_GHOST_LEVELS());
  const int pieces = outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES());
  if (ghosts > 0 && pieces > 1)
  {
    int whole[6], own[6];
    outInfo->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), whole);
    vtkNew<vtkExtentTranslator> translator;
    translator->PieceToExtentThreadSafe(
      outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER()), pieces, 0, whole, own,
      vtkExtentTranslator::BLOCK_MODE, 0);
    output->GenerateGhostArray(own);
  }
  return 1;
}

//------------------------------------------------------------------------------
void vtkBezierVolumeSource::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Shape: " << (this->Shape == TORUS ? "Torus" : "WarpedGrid") << "\n";
  os << indent << "Dimensions: (" << this->Dimensions[0] << ", " << this->Dimensions[1] << ", "
     << this->Dimensions[2] << ")\n";
  os << indent << "WarpAmplitude: " << this->WarpAmplitude << "\n";
}
