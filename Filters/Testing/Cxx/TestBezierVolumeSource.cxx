// SPDX-License-Identifier: BSD-3-Clause
// The built-in grids: sizes, the torus' exact shape and the scalar field at the nodes.
#include "vtkBezierVolumeSource.h"
#include "vtkDataArray.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkStructuredGrid.h"

#include <cmath>
#include <iostream>
#include <sstream>

int TestBezierVolumeSource(int, char*[])
{
  int failures = 0;
  vtkNew<vtkBezierVolumeSource> source;
  source->Update();
  vtkStructuredGrid* torus = source->GetOutput();
  int dims[3];
  torus->GetDimensions(dims);
  if (dims[0] != 2 || dims[1] != 2 || dims[2] != 4 || torus->GetNumberOfCells() != 3)
  {
    std::cerr << "torus: expected the paper's 3 voxels, got " << torus->GetNumberOfCells() << "\n";
    ++failures;
  }
  for (vtkIdType p = 0; p < torus->GetNumberOfPoints(); ++p)
  {
    double x[3];
    torus->GetPoint(p, x);
    const double r = std::hypot(x[0], x[1]);
    if (std::fabs(std::fabs(r - 2.0) - 0.5) > 1e-12 || std::fabs(std::fabs(x[2]) - 0.5) > 1e-12)
    {
      std::cerr << "torus node off the square section: r " << r << " z " << x[2] << "\n";
      ++failures;
    }
    const double s = torus->GetPointData()->GetScalars()->GetTuple1(p);
    if (std::fabs(s - source->EvaluateScalar(x)) > 1e-12)
    {
      std::cerr << "torus scalar mismatch\n";
      ++failures;
    }
  }
  source->SetShapeToWarpedGrid();
  source->SetDimensions(9, 7, 5);
  source->SetDimensions(1, 0, 5000); // clamped to [2, 1024]
  int clamped[3];
  source->GetDimensions(clamped);
  if (clamped[0] != 2 || clamped[1] != 2 || clamped[2] != 1024)
  {
    std::cerr << "dimensions not clamped\n";
    ++failures;
  }
  source->SetDimensions(9, 7, 5);
  source->Update();
  vtkStructuredGrid* warped = source->GetOutput();
  if (warped->GetNumberOfPoints() != 9 * 7 * 5 || !warped->GetPointData()->GetArray("Velocity") ||
    warped->GetPointData()->GetArray("Velocity")->GetNumberOfComponents() != 3)
  {
    std::cerr << "warped grid: wrong size or arrays\n";
    ++failures;
  }
  for (vtkIdType p = 0; p < warped->GetNumberOfPoints(); ++p)
  {
    double x[3];
    warped->GetPoint(p, x);
    if (std::fabs(warped->GetPointData()->GetScalars()->GetTuple1(p) - source->EvaluateScalar(x)) >
      1e-12)
    {
      std::cerr << "warped scalar mismatch\n";
      ++failures;
      break;
    }
  }
  std::ostringstream print;
  source->Print(print);
  if (print.str().find("WarpAmplitude") == std::string::npos)
  {
    ++failures;
  }
  return failures == 0 ? 0 : 1;
}
