// SPDX-License-Identifier: BSD-3-Clause
// The mapper's window-free path (RenderImage) on numbers:
// 1. the image of a structured grid equals the image of the filter's Bezier cells of it;
// 2. a homogeneous slab of thickness L meshed with strongly non-uniform warped cells gives, in
//    Physical mode, 1 - (1 - a)^(ds/u) at each covered pixel within 1% (ds its ray's path);
// 3. a single cell in PerLayer mode gives alpha_voxel; MinZ and Topological agree on it;
// 4. bad input: clear messages, no crash (no scalars, cell scalars, 2-D grid, mixed cells).
// 5. progress is monotone, an abort stops the render; the state is a few dozen bytes per cell;
// 6. threads: the one-thread image bit for bit, every cell counted once.
// 7. cells of zero opacity over their data range are skipped, the image and depth the same
//    bit for bit (Physical and PerLayer).
#include "vtkBezierVolumeMapper.h"
#include "vtkBezierVolumeSource.h"
#include "vtkCallbackCommand.h"
#include "vtkCamera.h"
#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCommand.h"
#include "vtkDataObject.h"
#include "vtkDoubleArray.h"
#include "vtkFloatArray.h"
#include "vtkHigherOrderHexahedron.h"
#include "vtkMatrix4x4.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkStructuredGrid.h"
#include "vtkStructuredGridToBezierHexahedra.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolumeProperty.h"

#include "bvMapperTestUtilities.h"

#include <cmath>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace
{
int Failures = 0;
#define CHECK(cond, what)                                                                          \
  do                                                                                               \
  {                                                                                                \
    if (!(cond))                                                                                   \
    {                                                                                              \
      std::cerr << __LINE__ << ": " << what << "\n";                                               \
      ++Failures;                                                                                  \
    }                                                                                              \
  } while (0)

class MessageCounter : public vtkCommand
{
public:
  static MessageCounter* New() { return new MessageCounter; }
  void Execute(vtkObject*, unsigned long event, void* data) override
  {
    const std::string text = data ? static_cast<const char*>(data) : "";
    if (event == vtkCommand::ErrorEvent)
    {
      ++this->Errors;
      this->Last = text;
    }
    else
    {
      ++this->Warnings;
      this->LastWarning = text;
    }
  }
  int Errors = 0, Warnings = 0;
  std::string Last, LastWarning;
};

struct View
{
  vtkNew<vtkCamera> Camera;
  int Size = 96;
  vtkMatrix4x4* WorldToView() { return this->Camera->GetModelViewTransformMatrix(); }
  vtkMatrix4x4* Projection() { return this->Camera->GetProjectionTransformMatrix(1.0, -1, 1); }
};

// A perspective camera from position to focal point, z up, clipping range [0.5, 10].
void ZUpCamera(View& view, double px, double py, double pz, double fx, double fy, double fz)
{
  view.Camera->SetPosition(px, py, pz);
  view.Camera->SetFocalPoint(fx, fy, fz);
  view.Camera->SetViewUp(0, 0, 1);
  view.Camera->SetClippingRange(0.5, 10);
}

// The camera of the warped-grid scenes (threads, transparent cells): oblique, from above.
void ObliqueCamera(View& view)
{
  view.Camera->SetPosition(2.2, -1.6, 2.4);
  view.Camera->SetFocalPoint(0.5, 0.5, 0.5);
  view.Camera->SetClippingRange(0.5, 10);
}

bool Render(
  vtkBezierVolumeMapper* mapper, vtkVolumeProperty* property, View& view, vtkFloatArray* rgba)
{
  vtkNew<vtkFloatArray> depth;
  return mapper->RenderImage(
           property, view.WorldToView(), view.Projection(), view.Size, view.Size, rgba, depth) == 1;
}

// The largest difference between two images' values; sum receives the first's sum.
double LargestDifference(vtkFloatArray* a, vtkFloatArray* b, double& sum)
{
  double worst = 0.0;
  sum = 0.0;
  for (vtkIdType i = 0; i < a->GetNumberOfValues(); ++i)
  {
    worst = std::max(worst, double(std::fabs(a->GetValue(i) - b->GetValue(i))));
    sum += a->GetValue(i);
  }
  return worst;
}

// 1. Structured input vs the filter's Bezier cells.
void TestStructuredEqualsBezier()
{
  vtkNew<vtkBezierVolumeSource> source;
  source->SetShapeToWarpedGrid();
  source->SetDimensions(6, 5, 4);
  source->Update();
  double range[2];
  source->GetOutput()->GetPointData()->GetScalars()->GetRange(range);
  auto property = HueRampProperty(range[0], range[1], 0.7, 0.3);
  vtkNew<vtkStructuredGridToBezierHexahedra> filter;
  filter->SetInputConnection(source->GetOutputPort());
  filter->Update();
  View view;
  ZUpCamera(view, 2.5, -2.0, 3.0, 0.5, 0.5, 0.5);
  struct Case
  {
    int Sort;
    double Tension;
  };
  vtkNew<vtkFloatArray> tension1;
  for (const Case& c : { Case{ vtkBezierVolumeMapper::SORT_TOPOLOGICAL, 1.0 },
         Case{ vtkBezierVolumeMapper::SORT_MIN_Z, 1.0 },
         Case{ vtkBezierVolumeMapper::SORT_TOPOLOGICAL, 0.5 } })
  {
    const int sort = c.Sort;
    filter->SetTension(c.Tension);
    vtkNew<vtkBezierVolumeMapper> structured, bezier;
    structured->SetInputConnection(source->GetOutputPort());
    bezier->SetInputConnection(filter->GetOutputPort());
    structured->SetSortMode(sort);
    bezier->SetSortMode(sort);
    structured->SetTension(c.Tension);
    structured->Update();
    bezier->Update();
    vtkNew<vtkFloatArray> a, b;
    CHECK(Render(structured, property, view, a) && Render(bezier, property, view, b),
      "RenderImage failed");
    double worst = 0.0, sum = 0.0, diff = 0.0;
    int differ = 0;
    for (vtkIdType i = 0; i < a->GetNumberOfValues(); ++i)
    {
      const double d = std::fabs(a->GetValue(i) - b->GetValue(i));
      worst = std::max(worst, d);
      sum += a->GetValue(i);
      diff += d;
      differ += d > 1e-4;
    }
    std::cout << "structured vs Bezier cells: worst " << worst << ", mean "
              << diff / a->GetNumberOfValues() << ", " << differ << " of " << a->GetNumberOfValues()
              << " values differ by more than 1e-4\n";
    CHECK(sum > 100.0, "the warped grid's image is almost empty: " << sum);
    // The same control points (the filter and the mapper share the Catmull-Rom code and the
    // lattice is shared bit for bit), the same transfer table: the same image.
    CHECK(worst < 1e-6, "structured and Bezier-cell images differ by " << worst);
    CHECK(structured->GetNumberOfCellsRendered() == 60 && bezier->GetNumberOfCellsRendered() == 60,
      "cells rendered " << structured->GetNumberOfCellsRendered() << " and "
                        << bezier->GetNumberOfCellsRendered());
    if (sort == vtkBezierVolumeMapper::SORT_TOPOLOGICAL)
    {
      CHECK(structured->GetNumberOfCellsInCycles() == 0 && bezier->GetNumberOfCellsInCycles() == 0,
        "cycles in a convex grid");
    }
    if (c.Tension == 1.0 && sort == vtkBezierVolumeMapper::SORT_TOPOLOGICAL)
    {
      tension1->DeepCopy(a);
    }
    if (c.Tension != 1.0)
    {
      double change = 0.0;
      for (vtkIdType i = 0; i < a->GetNumberOfValues(); ++i)
        change += std::fabs(a->GetValue(i) - tension1->GetValue(i));
      CHECK(change > 1.0, "Tension 0.5 renders as Tension 1 (total change " << change << ")");
    }
  }
  filter->SetTension(1.0);
}

// 1c. A linear hexahedron next to a cubic Bezier one, paired by the four corners of the face
// between them but not sharing its inner points: each cell renders its own face (by its net,
// never by a face id, as the two nets differ). The Bezier face bulges away from the linear one,
// a gap the rays cross; the reference is the same two cells in two blocks of a multi-block
// (joined by their corners, keyed by their nets). A face given to the Bezier cell by id would
// take the linear cell's flat face as its entry.
void TestLinearNextToBezier()
{
  vtkNew<vtkPoints> points;
  vtkNew<vtkDoubleArray> scalars;
  auto data = [](double x, double y, double z) { return 0.2 + 0.3 * x + 0.2 * y - 0.1 * z; };
  auto add = [&](double x, double y, double z)
  {
    scalars->InsertNextValue(data(x, y, z));
    return points->InsertNextPoint(x, y, z);
  };
  // The linear cell [0, 1]^3 in VTK_HEXAHEDRON order; its face x = 1 is 1, 2, 6, 5.
  const int hexCorner[8][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 1, 1, 0 }, { 0, 1, 0 }, { 0, 0, 1 },
    { 1, 0, 1 }, { 1, 1, 1 }, { 0, 1, 1 } };
  vtkIdType hex[8];
  for (int v = 0; v < 8; ++v)
    hex[v] = add(hexCorner[v][0], hexCorner[v][1], hexCorner[v][2]);
  // The Bezier cell [1, 2] x [0, 1]^2, its face x = 1 (i = 0) on the linear cell's corners and
  // its four inner control points of that face pushed to x = 1.3.
  const int order[3] = { 3, 3, 3 };
  std::vector<vtkIdType> bez(64);
  for (int k = 0; k <= 3; ++k)
    for (int j = 0; j <= 3; ++j)
      for (int i = 0; i <= 3; ++i)
      {
        const int at = vtkHigherOrderHexahedron::PointIndexFromIJK(i, j, k, order);
        const bool corner = i == 0 && (j == 0 || j == 3) && (k == 0 || k == 3);
        const bool inner = i == 0 && j > 0 && j < 3 && k > 0 && k < 3;
        if (corner)
          bez[at] = hex[j == 0 ? (k == 0 ? 1 : 5) : (k == 0 ? 2 : 6)];
        else
          bez[at] = add(1.0 + i / 3.0 + (inner ? 0.3 : 0.0), j / 3.0, k / 3.0);
      }
  vtkNew<vtkDoubleArray> degrees;
  degrees->SetNumberOfComponents(3);
  degrees->InsertNextTuple3(1, 1, 1); // unused by the linear cell
  degrees->InsertNextTuple3(3, 3, 3);
  vtkNew<vtkUnstructuredGrid> both;
  both->SetPoints(points);
  both->GetPointData()->SetScalars(scalars);
  both->InsertNextCell(VTK_HEXAHEDRON, 8, hex);
  both->InsertNextCell(VTK_BEZIER_HEXAHEDRON, 64, bez.data());
  both->GetCellData()->SetHigherOrderDegrees(degrees);
  // The reference: each cell in a block of its own (all the points in both).
  vtkNew<vtkMultiBlockDataSet> blocks;
  for (int c = 0; c < 2; ++c)
  {
    vtkNew<vtkUnstructuredGrid> one;
    one->SetPoints(points);
    one->GetPointData()->SetScalars(scalars);
    if (c == 0)
      one->InsertNextCell(VTK_HEXAHEDRON, 8, hex);
    else
    {
      one->InsertNextCell(VTK_BEZIER_HEXAHEDRON, 64, bez.data());
      vtkNew<vtkDoubleArray> d;
      d->SetNumberOfComponents(3);
      d->InsertNextTuple3(3, 3, 3);
      one->GetCellData()->SetHigherOrderDegrees(d);
    }
    blocks->SetBlock(c, one);
  }
  auto property = HueRampProperty(0.1, 0.8, 0.9, 0.4);
  View view;
  view.Size = 80;
  ZUpCamera(view, -2.0, 0.8, 0.9, 1.0, 0.5, 0.5);
  vtkNew<vtkBezierVolumeMapper> together, apart;
  together->SetInputData(both);
  apart->SetInputData(blocks);
  vtkNew<vtkFloatArray> a, b;
  CHECK(Render(together, property, view, a) && Render(apart, property, view, b),
    "linear next to Bezier: RenderImage");
  double sum = 0.0;
  const double worst = LargestDifference(a, b, sum);
  std::cout << "linear next to Bezier: worst " << worst << " against two blocks\n";
  CHECK(sum > 10.0 && worst < 1e-5,
    "linear next to Bezier vs two blocks: differ by " << worst << " (image sum " << sum << ")");
  CHECK(together->GetNumberOfCellsRendered() == 2 && apart->GetNumberOfCellsRendered() == 2,
    "cells rendered " << together->GetNumberOfCellsRendered() << " and "
                      << apart->GetNumberOfCellsRendered());
}

// 1b. Any Bezier degrees 1..3 per axis: a cube with a linear field as a Bezier hexahedron of
// degrees (1, 2, 3) renders as the same cube as a VTK_HEXAHEDRON (degree elevation is exact).
// A grey transfer function gives grey pixels.
void TestDegreesAndGrey()
{
  auto corner = [](double a, double b, double c, double x[4])
  {
    x[0] = 0.2 + 0.6 * a + 0.1 * b * c;
    x[1] = 0.2 + 0.6 * b;
    x[2] = 0.6 * c + 0.05 * a;
    x[3] = 0.3 + 0.4 * a + 0.2 * c;
  };
  const int order[3] = { 1, 2, 3 };
  vtkNew<vtkPoints> bp;
  vtkNew<vtkDoubleArray> bs;
  const vtkIdType nb = (order[0] + 1) * (order[1] + 1) * (order[2] + 1);
  bp->SetNumberOfPoints(nb);
  bs->SetNumberOfValues(nb);
  for (int k = 0; k <= order[2]; ++k)
    for (int j = 0; j <= order[1]; ++j)
      for (int i = 0; i <= order[0]; ++i)
      {
        // Bezier control points of a trilinear map sit on the trilinear lattice.
        double x[4];
        corner(double(i) / order[0], double(j) / order[1], double(k) / order[2], x);
        const int id = vtkHigherOrderHexahedron::PointIndexFromIJK(i, j, k, order);
        bp->SetPoint(id, x);
        bs->SetValue(id, x[3]);
      }
  vtkNew<vtkUnstructuredGrid> bezierCell;
  bezierCell->SetPoints(bp);
  bezierCell->GetPointData()->SetScalars(bs);
  std::vector<vtkIdType> ids(nb);
  for (vtkIdType i = 0; i < nb; ++i)
    ids[i] = i;
  bezierCell->InsertNextCell(VTK_BEZIER_HEXAHEDRON, nb, ids.data());
  vtkNew<vtkDoubleArray> degrees;
  degrees->SetNumberOfComponents(3);
  degrees->InsertNextTuple3(order[0], order[1], order[2]);
  bezierCell->GetCellData()->SetHigherOrderDegrees(degrees);

  vtkNew<vtkPoints> hp;
  vtkNew<vtkDoubleArray> hs;
  const int hexCorner[8][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 1, 1, 0 }, { 0, 1, 0 }, { 0, 0, 1 },
    { 1, 0, 1 }, { 1, 1, 1 }, { 0, 1, 1 } };
  vtkIdType hexIds[8];
  for (int v = 0; v < 8; ++v)
  {
    double x[4];
    corner(hexCorner[v][0], hexCorner[v][1], hexCorner[v][2], x);
    hexIds[v] = hp->InsertNextPoint(x);
    hs->InsertNextValue(x[3]);
  }
  vtkNew<vtkUnstructuredGrid> hex;
  hex->SetPoints(hp);
  hex->GetPointData()->SetScalars(hs);
  hex->InsertNextCell(VTK_HEXAHEDRON, 8, hexIds);

  auto property = HueRampProperty(0.3, 0.9, 0.8, 0.3);
  View view;
  view.Size = 64;
  ZUpCamera(view, 2.0, -1.5, 2.5, 0.5, 0.5, 0.3);
  vtkNew<vtkBezierVolumeMapper> mb, mh;
  mb->SetInputData(bezierCell);
  mh->SetInputData(hex);
  vtkNew<vtkFloatArray> a, b;
  CHECK(Render(mb, property, view, a) && Render(mh, property, view, b), "degrees: RenderImage");
  double sum = 0.0;
  const double worst = LargestDifference(a, b, sum);
  CHECK(sum > 10.0 && worst < 1e-3,
    "degrees (1, 2, 3) vs VTK_HEXAHEDRON: differ by " << worst << " (image sum " << sum << ")");
  CHECK(mb->GetNumberOfCellsRendered() == 1, "the Bezier cell was not rendered");

  vtkNew<vtkVolumeProperty> grey;
  vtkNew<vtkPiecewiseFunction> ramp, opacity;
  ramp->AddPoint(0.3, 0.2);
  ramp->AddPoint(0.9, 1.0);
  opacity->AddPoint(0.3, 0.5);
  opacity->AddPoint(0.9, 0.5);
  grey->SetColor(ramp);
  grey->SetScalarOpacity(opacity);
  CHECK(Render(mh, grey, view, a), "grey: RenderImage");
  int coloured = 0, lit = 0;
  for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
  {
    const float* p = a->GetPointer(4 * i);
    lit += p[3] > 0.01f;
    coloured += std::fabs(p[0] - p[1]) > 1e-6f || std::fabs(p[1] - p[2]) > 1e-6f;
  }
  CHECK(lit > 100 && coloured == 0, "grey: " << coloured << " of " << lit << " pixels not grey");
}

// 2. The homogeneous warped slab, Physical mode, perspective from the top.
void TestSlab()
{
  const double L = 0.8, u = 0.5, alpha = 0.3;
  const int n = 6;
  vtkNew<vtkStructuredGrid> grid;
  grid->SetDimensions(n, n, n);
  vtkNew<vtkPoints> points;
  vtkNew<vtkDoubleArray> scalars;
  scalars->SetName("density");
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
      {
        const double s = double(i) / (n - 1), t = double(j) / (n - 1), r = double(k) / (n - 1);
        points->InsertNextPoint(s + 0.04 * std::sin(2 * M_PI * t),
          t + 0.04 * std::sin(2 * M_PI * s),
          L * (r + 0.12 * std::sin(M_PI * r) * std::sin(2 * M_PI * s + 1.0) * (1 + t)));
        scalars->InsertNextValue(2.0);
      }
  grid->SetPoints(points);
  grid->GetPointData()->SetScalars(scalars);
  vtkNew<vtkVolumeProperty> property;
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(0.0, alpha);
  opacity->AddPoint(4.0, alpha);
  property->SetScalarOpacity(opacity);
  property->SetScalarOpacityUnitDistance(u);
  View view;
  view.Camera->SetPosition(0.5, 0.5, 3.0);
  view.Camera->SetFocalPoint(0.5, 0.5, 0.0);
  view.Camera->SetViewUp(0, 1, 0);
  view.Camera->SetViewAngle(25.0);
  view.Camera->SetClippingRange(0.5, 5.0);
  vtkNew<vtkBezierVolumeMapper> mapper;
  mapper->SetInputData(grid);
  vtkNew<vtkFloatArray> rgba;
  CHECK(Render(mapper, property, view, rgba), "slab: RenderImage failed");
  vtkNew<vtkMatrix4x4> inv;
  vtkMatrix4x4::Invert(view.Projection(), inv);
  int covered = 0, bad = 0;
  double worst = 0.0;
  const double half = std::tan(12.5 * M_PI / 180.0);
  for (int y = 0; y < view.Size; ++y)
    for (int x = 0; x < view.Size; ++x)
    {
      const double nx = 2.0 * (x + 0.5) / view.Size - 1.0, ny = 2.0 * (y + 0.5) / view.Size - 1.0;
      // The ray's footprint at the slab's bottom (depth 3) and top (depth 3 - L).
      bool inside = true;
      for (double d : { 3.0, 3.0 - L })
      {
        const double wx = 0.5 + nx * d * half, wy = 0.5 + ny * d * half;
        inside = inside && wx > 0.1 && wx < 0.9 && wy > 0.1 && wy < 0.9;
      }
      if (!inside)
        continue;
      ++covered;
      const double factor = std::sqrt(1.0 + std::pow(nx * half, 2) + std::pow(ny * half, 2));
      const double expect = 1.0 - std::pow(1.0 - alpha, L * factor / u);
      const double a = rgba->GetComponent(y * view.Size + x, 3);
      const double err = std::fabs(a - expect) / expect;
      worst = std::max(worst, err);
      bad += err > 0.01;
    }
  CHECK(covered > 1000 && bad == 0,
    "slab: " << bad << " of " << covered << " pixels off by > 1% (worst " << worst << ")");
  std::cout << "slab: " << covered << " pixels, worst relative error " << worst << "\n";
}

// 3. One cell in PerLayer mode: alpha_voxel where the ray crosses the whole cell.
void TestPerLayerCell()
{
  vtkNew<vtkStructuredGrid> grid;
  grid->SetDimensions(2, 2, 2);
  vtkNew<vtkPoints> points;
  vtkNew<vtkDoubleArray> scalars;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i)
      {
        points->InsertNextPoint(0.2 + 0.6 * i, 0.2 + 0.6 * j, 0.3 * k + 0.1 * i * j);
        scalars->InsertNextValue(1.0);
      }
  grid->SetPoints(points);
  grid->GetPointData()->SetScalars(scalars);
  vtkNew<vtkVolumeProperty> property;
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(0.0, 0.4);
  opacity->AddPoint(2.0, 0.4);
  property->SetScalarOpacity(opacity);
  View view;
  view.Size = 64;
  view.Camera->SetPosition(0.5, 0.5, 3.0);
  view.Camera->SetFocalPoint(0.5, 0.5, 0.0);
  view.Camera->SetViewUp(0, 1, 0);
  view.Camera->ParallelProjectionOn();
  view.Camera->SetParallelScale(0.6);
  view.Camera->SetClippingRange(0.5, 5.0);
  vtkNew<vtkBezierVolumeMapper> mapper;
  mapper->SetInputData(grid);
  mapper->SetOpacityModeToPerLayer();
  vtkNew<vtkFloatArray> rgba;
  CHECK(Render(mapper, property, view, rgba), "cell: RenderImage failed");
  // Pixels whose ray crosses the middle of the cells ([0.25, 0.75]^2 in x, y), and how many of
  // them have alpha within 1e-4 of the expected value.
  int covered = 0, exact = 0;
  auto countAt = [&](double alpha)
  {
    covered = exact = 0;
    for (int y = 0; y < view.Size; ++y)
      for (int x = 0; x < view.Size; ++x)
      {
        const double wx = 0.5 + (2.0 * (x + 0.5) / view.Size - 1.0) * 0.6;
        const double wy = 0.5 + (2.0 * (y + 0.5) / view.Size - 1.0) * 0.6;
        if (wx < 0.25 || wx > 0.75 || wy < 0.25 || wy > 0.75)
          continue;
        ++covered;
        exact += std::fabs(rgba->GetComponent(y * view.Size + x, 3) - alpha) < 1e-4;
      }
  };
  countAt(0.4);
  CHECK(covered > 100 && exact == covered,
    "PerLayer: " << exact << " of " << covered << " pixels at alpha_voxel 0.4");

  // The paper's non-linear transfer function: a 2 x 2 x 2-cell box (m = 2), Gamma 2, so
  // N = 2 ln 2 and a ray through two cells gets 1 - (1 - a)^(2 / N).
  vtkNew<vtkStructuredGrid> box;
  box->SetDimensions(3, 3, 3);
  vtkNew<vtkPoints> boxPoints;
  vtkNew<vtkDoubleArray> boxScalars;
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i)
      {
        boxPoints->InsertNextPoint(0.2 + 0.3 * i, 0.2 + 0.3 * j, 0.15 * k);
        boxScalars->InsertNextValue(1.0);
      }
  box->SetPoints(boxPoints);
  box->GetPointData()->SetScalars(boxScalars);
  mapper->SetInputData(box);
  mapper->UseThicknessCorrectionOn();
  mapper->SetGamma(2.0);
  CHECK(Render(mapper, property, view, rgba), "thickness: RenderImage failed");
  const double expect = 1.0 - std::pow(1.0 - 0.4, 2.0 / (2.0 * std::log(2.0)));
  countAt(expect);
  CHECK(covered > 100 && exact == covered,
    "thickness correction: " << exact << " of " << covered << " pixels at " << expect);
}

// 5. Progress is reported, and an abort requested from a progress observer stops the render.
class Aborter : public vtkCommand
{
public:
  static Aborter* New() { return new Aborter; }
  void Execute(vtkObject* caller, unsigned long, void* data) override
  {
    const double progress = *static_cast<double*>(data);
    this->Monotone = this->Monotone && progress >= this->Last;
    this->Last = progress;
    ++this->Calls;
    if (this->AbortAt >= 0.0 && progress >= this->AbortAt)
      static_cast<vtkAlgorithm*>(caller)->SetAbortExecute(1);
  }
  double AbortAt = -1.0, Last = 0.0;
  int Calls = 0;
  bool Monotone = true;
};

void TestProgressAndAbort()
{
  vtkNew<vtkBezierVolumeSource> source;
  source->SetShapeToWarpedGrid();
  source->SetDimensions(12, 12, 12);
  auto property = HueRampProperty(0.0, 1.0, 0.5, 0.3);
  View view;
  view.Size = 64;
  view.Camera->SetPosition(2.5, -2.0, 3.0);
  view.Camera->SetFocalPoint(0.5, 0.5, 0.5);
  view.Camera->SetClippingRange(0.5, 10);
  vtkNew<vtkBezierVolumeMapper> mapper;
  mapper->SetInputConnection(source->GetOutputPort());
  mapper->Update();
  int starts = 0, ends = 0;
  vtkNew<vtkCallbackCommand> onStart, onEnd;
  onStart->SetClientData(&starts);
  onEnd->SetClientData(&ends);
  onStart->SetCallback([](vtkObject*, unsigned long, void* n, void*) { ++*static_cast<int*>(n); });
  onEnd->SetCallback([](vtkObject*, unsigned long, void* n, void*) { ++*static_cast<int*>(n); });
  mapper->AddObserver(vtkCommand::VolumeMapperRenderStartEvent, onStart);
  mapper->AddObserver(vtkCommand::VolumeMapperRenderEndEvent, onEnd);
  vtkNew<Aborter> progress;
  mapper->AddObserver(vtkCommand::ProgressEvent, progress);
  vtkNew<vtkFloatArray> rgba;
  CHECK(Render(mapper, property, view, rgba), "progress: RenderImage failed");
  CHECK(progress->Calls >= 5 && progress->Monotone && progress->Last == 1.0,
    "progress: " << progress->Calls << " calls, last " << progress->Last);
  const vtkIdType full = mapper->GetNumberOfCellsRendered();
  CHECK(starts == 1 && ends == 1, "render events: " << starts << " starts, " << ends << " ends");
  // Memory linear in the input and small: bytes of mapper state per cell of a 11^3-cell grid,
  // within the performance goal's 64 (about 26 per frame, 32 for the cells' world boxes and
  // data ranges).
  const double perCell = double(mapper->GetStateMemorySize()) / 1331.0;
  std::cout << "mapper state: " << perCell << " bytes per cell (structured input)\n";
  CHECK(perCell > 34.0 && perCell <= 64.0, "mapper state " << perCell << " bytes per cell");
  vtkNew<Aborter> abort;
  abort->AbortAt = 0.5;
  const unsigned long tag = mapper->AddObserver(vtkCommand::ProgressEvent, abort);
  CHECK(!Render(mapper, property, view, rgba), "abort: RenderImage did not report the abort");
  CHECK(mapper->GetNumberOfCellsRendered() < full,
    "abort: " << mapper->GetNumberOfCellsRendered() << " of " << full << " cells rendered");
  mapper->RemoveObserver(tag);
  // SetInputArrayToProcess selects the scalars: the Velocity magnitude differs from Scalars.
  vtkNew<vtkFloatArray> byDefault, byVelocity, byComponent;
  CHECK(Render(mapper, property, view, byDefault), "default scalars");
  mapper->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "Velocity");
  CHECK(Render(mapper, property, view, byVelocity), "Velocity magnitude");
  mapper->SetVectorModeToComponent();
  mapper->SetVectorComponent(2);
  CHECK(Render(mapper, property, view, byComponent), "Velocity z");
  double d1 = 0.0, d2 = 0.0;
  for (vtkIdType i = 0; i < byDefault->GetNumberOfValues(); ++i)
  {
    d1 += std::fabs(byDefault->GetValue(i) - byVelocity->GetValue(i));
    d2 += std::fabs(byVelocity->GetValue(i) - byComponent->GetValue(i));
  }
  CHECK(d1 > 1.0 && d2 > 1.0, "array selection has no effect: " << d1 << ", " << d2);
  std::ostringstream os;
  mapper->Print(os);
  CHECK(os.str().find("CellsRendered") != std::string::npos, "PrintSelf lacks the statistics");
}

// 4. Bad input.
void TestBadInput()
{
  vtkNew<MessageCounter> counter;
  auto property = HueRampProperty(0.0, 1.0, 0.5, 1.0);
  View view;
  view.Size = 16;
  view.Camera->SetPosition(0, 0, 5);
  vtkNew<vtkFloatArray> rgba;
  {
    // No scalars.
    vtkNew<vtkStructuredGrid> grid;
    grid->SetDimensions(2, 2, 2);
    vtkNew<vtkPoints> points;
    for (int p = 0; p < 8; ++p)
      points->InsertNextPoint(p & 1, (p >> 1) & 1, (p >> 2) & 1);
    grid->SetPoints(points);
    vtkNew<vtkBezierVolumeMapper> mapper;
    mapper->AddObserver(vtkCommand::ErrorEvent, counter);
    mapper->SetInputData(grid);
    CHECK(!Render(mapper, property, view, rgba), "no scalars: rendered");
    CHECK(counter->Errors == 1 && counter->Last.find("No scalars") != std::string::npos,
      "no scalars: message '" << counter->Last << "'");
    // Cell scalars only.
    vtkNew<vtkDoubleArray> cellScalars;
    cellScalars->InsertNextValue(1.0);
    grid->GetCellData()->SetScalars(cellScalars);
    mapper->SetScalarModeToUseCellData();
    CHECK(!Render(mapper, property, view, rgba), "cell scalars: rendered");
    CHECK(counter->Errors == 2 && counter->Last.find("Cell scalars") != std::string::npos,
      "cell scalars: message '" << counter->Last << "'");
  }
  {
    // A 2-D grid (one layer of points).
    vtkNew<vtkStructuredGrid> grid;
    grid->SetDimensions(3, 3, 1);
    vtkNew<vtkPoints> points;
    vtkNew<vtkDoubleArray> s;
    for (int p = 0; p < 9; ++p)
    {
      points->InsertNextPoint(p % 3, p / 3, 0);
      s->InsertNextValue(p);
    }
    grid->SetPoints(points);
    grid->GetPointData()->SetScalars(s);
    vtkNew<vtkBezierVolumeMapper> mapper;
    mapper->AddObserver(vtkCommand::ErrorEvent, counter);
    mapper->SetInputData(grid);
    const int before = counter->Errors;
    CHECK(!Render(mapper, property, view, rgba), "2-D grid: rendered");
    CHECK(counter->Errors == before + 1, "2-D grid: no error message");
  }
  {
    // Mixed cells: one hexahedron and one tetrahedron; NaN scalars on a third (hexahedron).
    vtkNew<vtkUnstructuredGrid> ug;
    vtkNew<vtkPoints> points;
    vtkNew<vtkDoubleArray> s;
    for (int p = 0; p < 8; ++p)
    {
      points->InsertNextPoint(p & 1, (p >> 1) & 1, (p >> 2) & 1);
      s->InsertNextValue(0.5);
    }
    for (int p = 0; p < 8; ++p)
    {
      points->InsertNextPoint(3 + (p & 1), (p >> 1) & 1, (p >> 2) & 1);
      s->InsertNextValue(p == 3 ? std::nan("") : 0.5);
    }
    ug->SetPoints(points);
    ug->GetPointData()->SetScalars(s);
    const vtkIdType hex[8] = { 0, 1, 3, 2, 4, 5, 7, 6 };
    const vtkIdType hex2[8] = { 8, 9, 11, 10, 12, 13, 15, 14 };
    const vtkIdType tet[4] = { 0, 1, 2, 4 };
    ug->InsertNextCell(VTK_HEXAHEDRON, 8, hex);
    ug->InsertNextCell(VTK_TETRA, 4, tet);
    ug->InsertNextCell(VTK_HEXAHEDRON, 8, hex2);
    vtkNew<vtkBezierVolumeMapper> mapper;
    mapper->AddObserver(vtkCommand::WarningEvent, counter);
    mapper->SetInputData(ug);
    view.Camera->SetPosition(0.5, 0.5, 5);
    view.Camera->SetFocalPoint(0.5, 0.5, 0);
    CHECK(Render(mapper, property, view, rgba), "mixed cells: not rendered");
    CHECK(counter->Warnings == 2 && mapper->GetNumberOfCellsRendered() == 1,
      "mixed cells: " << counter->Warnings << " warnings, " << mapper->GetNumberOfCellsRendered()
                      << " cells rendered (last warning '" << counter->LastWarning << "')");
    // The input is not modified.
    CHECK(ug->GetNumberOfCells() == 3 && std::isnan(s->GetValue(11)), "input modified");
  }
}
} // namespace

// 6. Threads: every pixel is composited in visibility order by one thread, also where a thread
// hands rows over to another between two batches of cells: the one-thread image bit for bit,
// every cell counted once (a cell across two bands is rendered in both: at least the samples).
void TestThreads()
{
  vtkNew<vtkBezierVolumeSource> source;
  source->SetShapeToWarpedGrid();
  source->SetDimensions(13, 13, 13);
  auto property = HueRampProperty(0.0, 1.0, 0.5, 0.4);
  View view;
  ObliqueCamera(view);
  vtkNew<vtkBezierVolumeMapper> mapper;
  mapper->SetInputConnection(source->GetOutputPort());
  vtkNew<vtkFloatArray> one, many;
  mapper->SetNumberOfThreads(1);
  CHECK(Render(mapper, property, view, one), "threads: RenderImage failed on 1 thread");
  const vtkIdType cells = mapper->GetNumberOfCellsRendered();
  const vtkIdType samples = mapper->GetNumberOfSamples();
  double sum = 0.0;
  for (vtkIdType i = 0; i < one->GetNumberOfValues(); ++i)
    sum += one->GetValue(i);
  CHECK(cells > 1000 && sum > 100.0, "threads: " << cells << " cells, image sum " << sum);
  auto same = [&](int threads, const char* when)
  {
    CHECK(Render(mapper, property, view, many), "threads: RenderImage failed on " << threads);
    vtkIdType differ = 0;
    for (vtkIdType i = 0; i < one->GetNumberOfValues(); ++i)
      differ += one->GetValue(i) != many->GetValue(i) ? 1 : 0;
    std::cout << threads << " threads (" << when << "): " << differ
              << " values differ from 1 thread, " << mapper->GetNumberOfSamples()
              << " samples (1 thread: " << samples << "), scratch "
              << mapper->GetScratchMemorySize() << " bytes\n";
    CHECK(differ == 0,
      threads << " threads (" << when << "): " << differ << " values differ from 1 thread");
    CHECK(mapper->GetNumberOfCellsRendered() == cells && mapper->GetNumberOfSamples() >= samples,
      threads << " threads: " << mapper->GetNumberOfCellsRendered() << " cells, "
              << mapper->GetNumberOfSamples() << " samples; 1 thread: " << cells << ", "
              << samples);
    // A renderer per thread is kept for the next frames (up to the most threads used), its
    // per-pixel state bounded.
    const vtkIdType scratch = mapper->GetScratchMemorySize();
    CHECK(scratch > 0 && scratch < 16 * (vtkIdType(48) << 20),
      threads << " threads: scratch of " << scratch << " bytes");
  };
  for (int threads : { 2, 3, 5, 16 })
  {
    mapper->SetNumberOfThreads(threads);
    same(threads, "first frame"); // bands cut by the cells' box widths
    same(threads, "again");       // by the rows' times in the frame before
  }
  // Fewer threads, then one between two frames on two (the renderers and the rows' times are
  // kept); released, none; the image stays the same.
  mapper->SetNumberOfThreads(2);
  same(2, "after 16");
  mapper->SetNumberOfThreads(1);
  same(1, "after 2");
  mapper->SetNumberOfThreads(2);
  same(2, "after 1");
  const vtkIdType two = mapper->GetScratchMemorySize();
  // The renderer of a thread unused for more than 8 frames in a row is freed: nine frames on
  // one thread free the second one's (where the machine runs two), the image the same.
  mapper->SetNumberOfThreads(1);
  for (int i = 0; i < 9; ++i)
    same(1, "second idle");
  const vtkIdType idle = mapper->GetScratchMemorySize();
  CHECK(std::thread::hardware_concurrency() < 2 ? idle <= two : idle < two,
    "threads: scratch of " << idle << " bytes after 9 frames on 1 thread, " << two
                           << " on 2 threads");
  mapper->SetNumberOfThreads(2);
  mapper->ReleaseGraphicsResources(nullptr);
  CHECK(mapper->GetScratchMemorySize() == 0,
    "threads: scratch of " << mapper->GetScratchMemorySize() << " bytes after release");
  same(2, "after release");
  CHECK(two > 0, "threads: no scratch kept on 2 threads");
}

// 7. SkipTransparentCells: opacity 0 over the lower half of the data range and near its top.
void TestTransparentCells()
{
  vtkNew<vtkBezierVolumeSource> source;
  source->SetShapeToWarpedGrid();
  source->SetDimensions(13, 13, 13);
  source->Update();
  double r[2];
  vtkStructuredGrid::SafeDownCast(source->GetOutputDataObject(0))
    ->GetPointData()
    ->GetScalars()
    ->GetRange(r);
  auto property = HueRampProperty(r[0], r[1], 0.5, 0.4);
  vtkPiecewiseFunction* opacity = property->GetScalarOpacity();
  opacity->RemoveAllPoints();
  opacity->AddPoint(r[0], 0.0);
  opacity->AddPoint(r[0] + 0.5 * (r[1] - r[0]), 0.0);
  opacity->AddPoint(r[0] + 0.8 * (r[1] - r[0]), 0.7);
  opacity->AddPoint(r[0] + 0.9 * (r[1] - r[0]), 0.0);
  opacity->AddPoint(r[1], 0.0);
  View view;
  ObliqueCamera(view);
  vtkNew<vtkBezierVolumeMapper> mapper;
  mapper->SetInputConnection(source->GetOutputPort());
  mapper->SetNumberOfThreads(2);
  for (bool perLayer : { false, true })
  {
    mapper->SetOpacityMode(
      perLayer ? vtkBezierVolumeMapper::PER_LAYER : vtkBezierVolumeMapper::PHYSICAL);
    vtkNew<vtkFloatArray> rgba[2], depth[2];
    vtkIdType rendered[2], transparent[2];
    for (int skip : { 0, 1 })
    {
      mapper->SetSkipTransparentCells(skip);
      CHECK(mapper->RenderImage(property, view.WorldToView(), view.Projection(), view.Size,
              view.Size, rgba[skip], depth[skip]) == 1,
        "transparent cells: RenderImage failed");
      rendered[skip] = mapper->GetNumberOfCellsRendered();
      transparent[skip] = mapper->GetNumberOfCellsTransparent();
    }
    vtkIdType differ = 0, covered = 0;
    for (vtkIdType i = 0; i < rgba[0]->GetNumberOfValues(); ++i)
      differ += rgba[0]->GetValue(i) != rgba[1]->GetValue(i) ? 1 : 0;
    for (vtkIdType i = 0; i < depth[0]->GetNumberOfValues(); ++i)
    {
      differ += depth[0]->GetValue(i) != depth[1]->GetValue(i) ? 1 : 0;
      covered += depth[0]->GetValue(i) < VTK_FLOAT_MAX ? 1 : 0;
    }
    std::cout << "transparent cells (" << (perLayer ? "PerLayer" : "Physical")
              << "): " << transparent[1] << " skipped, " << rendered[1]
              << " rendered (all: " << rendered[0] << "), " << differ << " values differ\n";
    CHECK(differ == 0, "transparent cells: " << differ << " values differ when skipped");
    CHECK(transparent[0] == 0 && transparent[1] > 200 && rendered[1] > 100 &&
        rendered[1] + transparent[1] <= rendered[0] + 50 && rendered[1] < rendered[0] &&
        covered > 500,
      "transparent cells: " << transparent[1] << " skipped (" << transparent[0] << " when off), "
                            << rendered[1] << " of " << rendered[0] << " rendered, " << covered
                            << " pixels covered");
  }
}

int TestBezierVolumeMapperNumbers(int, char*[])
{
  TestTransparentCells();
  TestThreads();
  TestStructuredEqualsBezier();
  TestDegreesAndGrey();
  TestLinearNextToBezier();
  TestSlab();
  TestPerLayerCell();
  TestBadInput();
  TestProgressAndAbort();
  return Failures == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
