// SPDX-License-Identifier: BSD-3-Clause
// Composite inputs, window-free: a warped grid cut into three point-matched blocks renders as
// the whole grid does.
// 1. Trilinear: the same image (the cells are the same; the blocks' shared faces are joined,
//    216 of them, so the visibility order is one of the whole grid's; cells tying in depth go
//    brick by brick of each block, so early termination may cull a few others).
// 2. Tricubic: within 40 dB of the whole grid (the tangents across the cuts are one-sided), and
//    within 40 dB of the reference renderer on the same blocks; blocks given as the filter's
//    Bezier cells, or mixed with structured ones, render the same image.
// 3. Bad blocks (no scalars, cell scalars, a polydata block, a 2-D grid, empty pieces) are
//    skipped with warnings that name them, the rest renders as without them; nothing
//    renderable is an error.
// 4. A closed annulus (an O-grid whose first and last node sheets coincide): its seam's faces
//    are joined, and the image matches the reference.
#include "vtkBezierVolumeMapper.h"
#include "vtkBezierVolumeSource.h"
#include "vtkCamera.h"
#include "vtkCellData.h"
#include "vtkCommand.h"
#include "vtkDoubleArray.h"
#include "vtkFloatArray.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkStructuredGrid.h"
#include "vtkStructuredGridToBezierHexahedra.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolumeProperty.h"

#include "bvMapperTestUtilities.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace
{

// Nodes [lo, hi] (inclusive, per axis) of a structured grid, with its point data.
vtkSmartPointer<vtkStructuredGrid> SubGrid(
  vtkStructuredGrid* grid, const int lo[3], const int hi[3])
{
  int dims[3];
  grid->GetDimensions(dims);
  auto out = vtkSmartPointer<vtkStructuredGrid>::New();
  out->SetDimensions(hi[0] - lo[0] + 1, hi[1] - lo[1] + 1, hi[2] - lo[2] + 1);
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkPointData* in = grid->GetPointData();
  out->GetPointData()->CopyAllocate(in);
  vtkIdType next = 0;
  for (int k = lo[2]; k <= hi[2]; ++k)
    for (int j = lo[1]; j <= hi[1]; ++j)
      for (int i = lo[0]; i <= hi[0]; ++i)
      {
        const vtkIdType id = i + static_cast<vtkIdType>(dims[0]) * (j + dims[1] * k);
        points->InsertNextPoint(grid->GetPoint(id));
        out->GetPointData()->CopyData(in, id, next++);
      }
  out->SetPoints(points);
  return out;
}

// The grid in three blocks: i in [0, 6]; i in [6, 12] with k in [0, 5]; i in [6, 12] with k in
// [5, 12] (nodes; a 13^3-node grid).
vtkSmartPointer<vtkMultiBlockDataSet> ThreeBlocks(vtkStructuredGrid* grid, bool bezierBC)
{
  const int a0[3] = { 0, 0, 0 }, a1[3] = { 6, 12, 12 };
  const int b0[3] = { 6, 0, 0 }, b1[3] = { 12, 12, 5 };
  const int c0[3] = { 6, 0, 5 }, c1[3] = { 12, 12, 12 };
  auto mb = vtkSmartPointer<vtkMultiBlockDataSet>::New();
  mb->SetBlock(0, SubGrid(grid, a0, a1));
  int index = 1;
  for (auto sub : { SubGrid(grid, b0, b1), SubGrid(grid, c0, c1) })
  {
    if (bezierBC)
    {
      vtkNew<vtkStructuredGridToBezierHexahedra> filter;
      filter->SetInputData(sub);
      filter->Update();
      mb->SetBlock(index++, filter->GetOutput());
    }
    else
    {
      mb->SetBlock(index++, sub);
    }
  }
  return mb;
}

struct View
{
  vtkNew<vtkCamera> Camera;
  vtkSmartPointer<vtkVolumeProperty> Property;
};

bool Render(vtkBezierVolumeMapper* mapper, View& view, int size, vtkFloatArray* rgba)
{
  vtkNew<vtkFloatArray> depth;
  return mapper->RenderImage(view.Property, view.Camera->GetModelViewTransformMatrix(),
           view.Camera->GetProjectionTransformMatrix(1.0, -1, 1), size, size, rgba, depth) == 1;
}

double Alpha(vtkFloatArray* rgba)
{
  double sum = 0.0;
  for (vtkIdType i = 0; i < rgba->GetNumberOfTuples(); ++i)
    sum += rgba->GetValue(4 * i + 3);
  return sum;
}

void TestThreeBlocks(View& view, vtkStructuredGrid* whole)
{
  const int size = 160;
  auto blocks = ThreeBlocks(whole, false);
  auto mixed = ThreeBlocks(whole, true);
  vtkNew<vtkStructuredGridToBezierHexahedra> filter;
  filter->SetInputData(blocks);
  filter->Update();
  vtkDataObject* allBezier = filter->GetOutputDataObject(0);
  BVM_CHECK(vtkMultiBlockDataSet::SafeDownCast(allBezier),
    "the filter's output of blocks is "
    "not a multiblock");

  for (int interpolation : { vtkBezierVolumeMapper::TRILINEAR, vtkBezierVolumeMapper::TRICUBIC })
  {
    const bool cubic = interpolation == vtkBezierVolumeMapper::TRICUBIC;
    auto one = Mapper(whole), three = Mapper(blocks);
    one->SetInterpolationMode(interpolation);
    three->SetInterpolationMode(interpolation);
    vtkNew<vtkFloatArray> a, b;
    BVM_CHECK(Render(one, view, size, a) && Render(three, view, size, b), "render failed");
    BVM_CHECK(Alpha(a) > 0.05 * size * size, "blank image (alpha sum %g)", Alpha(a));
    BVM_CHECK(one->GetNumberOfJoinedFaces() == 0, "whole grid: %lld faces joined",
      static_cast<long long>(one->GetNumberOfJoinedFaces()));
    BVM_CHECK(three->GetNumberOfJoinedFaces() == 216, "three blocks: %lld faces joined, not 216",
      static_cast<long long>(three->GetNumberOfJoinedFaces()));
    // Every cell is rendered or culled in both; which ones early termination culls depends on
    // the order of cells that tie in depth (taken brick by brick of each block's grid,
    // bv::TileKeys): a few may differ.
    const long long r1 = one->GetNumberOfCellsRendered(), r3 = three->GetNumberOfCellsRendered();
    BVM_CHECK(r3 + three->GetNumberOfCellsCulled() == r1 + one->GetNumberOfCellsCulled() &&
        std::abs(r3 - r1) <= r1 / 100,
      "cells rendered / culled: %lld / %lld of three blocks, %lld / %lld of the whole grid", r3,
      static_cast<long long>(three->GetNumberOfCellsCulled()), r1,
      static_cast<long long>(one->GetNumberOfCellsCulled()));
    BVM_CHECK(three->GetNumberOfCellsInCycles() == 0, "%lld cells in cycles",
      static_cast<long long>(three->GetNumberOfCellsInCycles()));
    double maxError = 0.0;
    const double psnr = RgbPsnr(a, b, &maxError);
    std::printf("%s: three blocks vs whole grid %.1f dB, max error %.2g levels\n",
      cubic ? "tricubic" : "trilinear", psnr, 255.0 * maxError);
    if (!cubic)
    {
      BVM_CHECK(maxError < 1e-6, "trilinear blocks differ from the whole grid by %g", maxError);
      continue;
    }
    BVM_CHECK(psnr >= 40.0, "tricubic blocks vs whole grid %.1f dB < 40", psnr);

    // The filter's Bezier cells of the blocks (all, or two of three) render alike.
    for (vtkDataObject* other : { static_cast<vtkDataObject*>(mixed), allBezier })
    {
      auto m = Mapper(other);
      vtkNew<vtkFloatArray> c;
      BVM_CHECK(Render(m, view, size, c), "render failed");
      double e = 0.0;
      RgbPsnr(b, c, &e);
      BVM_CHECK(e < 1e-5, "%s blocks differ from structured blocks by %g",
        other == allBezier ? "Bezier" : "mixed", e);
      BVM_CHECK(m->GetNumberOfJoinedFaces() == 216, "%lld faces joined, not 216",
        static_cast<long long>(m->GetNumberOfJoinedFaces()));
    }

    // Against the reference renderer on the same blocks, at a smaller size (it is slow).
    auto ref = Mapper(blocks);
    ref->SetRenderMethodToReference();
    vtkNew<vtkFloatArray> r, small;
    const int rs = 64;
    BVM_CHECK(Render(ref, view, rs, r) && Render(three, view, rs, small), "render failed");
    const double refPsnr = RgbPsnr(small, r);
    std::printf("tricubic three blocks vs reference: %.1f dB\n", refPsnr);
    BVM_CHECK(refPsnr >= 40.0, "three blocks vs reference %.1f dB < 40", refPsnr);

    // The paper's sort also takes composites.
    three->SetSortModeToMinZ();
    vtkNew<vtkFloatArray> z;
    BVM_CHECK(Render(three, view, size, z) && Alpha(z) > 0.05 * size * size, "MinZ failed");
  }
}

void TestBadBlocks(View& view, vtkStructuredGrid* whole)
{
  const int size = 96;
  auto good = ThreeBlocks(whole, false);
  auto bad = vtkSmartPointer<vtkMultiBlockDataSet>::New();
  bad->SetBlock(0, good->GetBlock(0));
  // No point scalars at all.
  auto bare = vtkSmartPointer<vtkStructuredGrid>::New();
  bare->ShallowCopy(good->GetBlock(1));
  bare->GetPointData()->Initialize();
  bad->SetBlock(1, bare);
  // A polydata block.
  vtkNew<vtkPolyData> poly;
  vtkNew<vtkPoints> pp;
  pp->InsertNextPoint(0, 0, 0);
  poly->SetPoints(pp);
  poly->AllocateEstimate(1, 1);
  vtkIdType v = 0;
  poly->InsertNextCell(VTK_VERTEX, 1, &v);
  bad->SetBlock(2, poly);
  // A 2-D grid: no hexahedra.
  const int f0[3] = { 0, 0, 0 }, f1[3] = { 12, 12, 0 };
  bad->SetBlock(3, SubGrid(whole, f0, f1));
  // Empty pieces (as ranks without data hold), and a nested multiblock with the rest.
  bad->SetBlock(4, vtkSmartPointer<vtkUnstructuredGrid>::New());
  auto nested = vtkSmartPointer<vtkMultiBlockDataSet>::New();
  nested->SetBlock(0, good->GetBlock(2));
  bad->SetBlock(5, nested);
  auto validOnly = vtkSmartPointer<vtkMultiBlockDataSet>::New();
  validOnly->SetBlock(0, good->GetBlock(0));
  validOnly->SetBlock(1, good->GetBlock(2));

  vtkNew<Messages> messages;
  auto m = Mapper(bad, messages);
  m->SelectScalarArray(whole->GetPointData()->GetScalars()->GetName());
  m->SetScalarModeToUsePointFieldData();
  vtkNew<vtkFloatArray> a, b;
  BVM_CHECK(
    Render(m, view, size, a), "the valid blocks did not render: %s", messages->Errors.c_str());
  BVM_CHECK(messages->Warning("Block 2: No scalars to render"),
    "no warning naming the block without scalars: %s", messages->Warnings.c_str());
  BVM_CHECK(messages->Warning("1 block skipped: only vtkStructuredGrid"),
    "no warning for the polydata block: %s", messages->Warnings.c_str());
  BVM_CHECK(!messages->Errors.empty(), "no message for the 2-D block");
  std::printf("bad blocks: %zu bytes of warnings, %zu of errors\n", messages->Warnings.size(),
    messages->Errors.size());
  auto ref = Mapper(validOnly);
  ref->SelectScalarArray(whole->GetPointData()->GetScalars()->GetName());
  ref->SetScalarModeToUsePointFieldData();
  BVM_CHECK(Render(ref, view, size, b), "render failed");
  double e = 0.0;
  RgbPsnr(a, b, &e);
  BVM_CHECK(e < 1e-6 && Alpha(b) > 0.02 * size * size,
    "with bad blocks the image differs from the valid blocks' by %g", e);
  BVM_CHECK(m->GetNumberOfJoinedFaces() == 84, "%lld faces joined, not 84 (A|C)",
    static_cast<long long>(m->GetNumberOfJoinedFaces()));

  // Cell scalars only, in every block: nothing renderable.
  auto cells = vtkSmartPointer<vtkMultiBlockDataSet>::New();
  auto onlyCells = vtkSmartPointer<vtkStructuredGrid>::New();
  onlyCells->ShallowCopy(good->GetBlock(0));
  onlyCells->GetPointData()->Initialize();
  vtkNew<vtkDoubleArray> cs;
  cs->SetName("c");
  cs->SetNumberOfTuples(onlyCells->GetNumberOfCells());
  cs->FillValue(1.0);
  onlyCells->GetCellData()->SetScalars(cs);
  cells->SetBlock(0, onlyCells);
  cells->SetBlock(1, vtkSmartPointer<vtkUnstructuredGrid>::New());
  vtkNew<Messages> none;
  auto n = Mapper(cells, none);
  vtkNew<vtkFloatArray> c;
  BVM_CHECK(!Render(n, view, size, c), "a composite without point scalars rendered");
  BVM_CHECK(
    none->Error("Nothing to render"), "no error for nothing renderable: %s", none->Errors.c_str());
  BVM_CHECK(none->Warning("Block 1: Cell scalars are not supported") ||
      none->Warning("Block 1: No scalars"),
    "no warning naming the cell-scalar block: %s", none->Warnings.c_str());

  // An empty composite.
  vtkNew<vtkMultiBlockDataSet> empty;
  vtkNew<Messages> emptyMessages;
  auto e0 = Mapper(empty, emptyMessages);
  BVM_CHECK(!Render(e0, view, size, c) && emptyMessages->Error("Nothing to render"),
    "empty composite: %s", emptyMessages->Errors.c_str());
}

// An annulus of radii [1, 2], height [0, 0.6], nt node sheets around (the last on the first).
vtkSmartPointer<vtkStructuredGrid> Annulus(int nr, int nt, int nz)
{
  auto grid = vtkSmartPointer<vtkStructuredGrid>::New();
  grid->SetDimensions(nr, nt, nz);
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<vtkDoubleArray> s;
  s->SetName("s");
  const double pi = std::acos(-1.0);
  for (int k = 0; k < nz; ++k)
    for (int t = 0; t < nt; ++t)
      for (int r = 0; r < nr; ++r)
      {
        const int tt = t == nt - 1 ? 0 : t; // the seam: exactly the first sheet's nodes
        const double a = 2.0 * pi * tt / (nt - 1), rad = 1.0 + double(r) / (nr - 1);
        const double x = rad * std::cos(a), y = rad * std::sin(a), z = 0.6 * k / (nz - 1);
        points->InsertNextPoint(x, y, z);
        s->InsertNextValue(0.5 + 0.5 * std::sin(2.0 * a) * (rad - 1.0) + 0.3 * z);
      }
  grid->SetPoints(points);
  grid->GetPointData()->SetScalars(s);
  return grid;
}

void TestSeam()
{
  auto ring = Annulus(3, 17, 3); // 2 x 16 x 2 cells, 4 seam faces
  View view;
  view.Camera->SetPosition(1.0, -2.5, 5.0);
  view.Camera->SetFocalPoint(0.0, 0.0, 0.3);
  view.Camera->SetViewUp(0, 0, 1);
  view.Camera->SetClippingRange(0.5, 20.0);
  view.Property = HueRampProperty(0.0, 1.3, 0.9, 0.4);
  auto fd = Mapper(ring), ref = Mapper(ring);
  ref->SetRenderMethodToReference();
  vtkNew<vtkFloatArray> a, b;
  const int size = 96;
  BVM_CHECK(Render(fd, view, size, a) && Render(ref, view, size, b), "render failed");
  BVM_CHECK(Alpha(a) > 0.02 * size * size, "blank annulus");
  BVM_CHECK(fd->GetNumberOfJoinedFaces() == 4, "annulus seam: %lld faces joined, not 4",
    static_cast<long long>(fd->GetNumberOfJoinedFaces()));
  const double psnr = RgbPsnr(a, b);
  std::printf("annulus: %.1f dB against the reference, %lld cells in cycles\n", psnr,
    static_cast<long long>(fd->GetNumberOfCellsInCycles()));
  BVM_CHECK(psnr >= 40.0, "annulus vs reference %.1f dB < 40", psnr);
}

} // namespace

int TestBezierVolumeMapperMultiBlock(int, char*[])
{
  vtkNew<vtkBezierVolumeSource> source;
  source->SetShapeToWarpedGrid();
  source->SetDimensions(13, 13, 13);
  source->Update();
  vtkStructuredGrid* whole = source->GetOutput();
  View view;
  view.Camera->SetPosition(2.2, -1.6, 2.4);
  view.Camera->SetFocalPoint(0.5, 0.5, 0.5);
  view.Camera->SetViewUp(0, 0, 1);
  view.Camera->SetClippingRange(1.0, 20.0);
  double range[2];
  whole->GetPointData()->GetScalars()->GetRange(range);
  view.Property = HueRampProperty(range[0], range[1], 0.9, 0.1);

  TestThreeBlocks(view, whole);
  TestBadBlocks(view, whole);
  TestSeam();
  return MapperTestFailures() == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
