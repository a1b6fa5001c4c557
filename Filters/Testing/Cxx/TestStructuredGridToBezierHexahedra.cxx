// SPDX-License-Identifier: BSD-3-Clause
// Exact properties of vtkStructuredGridToBezierHexahedra, checked with VTK's own
// vtkBezierHexahedron: corners, interior agreement with the math core, C1 across faces, affine
// reproduction at physical points, the blunt fin, ghost pieces, bad input.
#include "vtkBezierHexahedron.h"
#include "vtkBezierVolumeGridNodes.h"
#include "vtkBezierVolumeSource.h"
#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCommand.h"
#include "vtkCompositeDataSet.h"
#include "vtkDoubleArray.h"
#include "vtkExecutive.h"
#include "vtkGenericCell.h"
#include "vtkMath.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkMultiBlockPLOT3DReader.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkProbeFilter.h"
#include "vtkSmartPointer.h"
#include "vtkStructuredGrid.h"
#include "vtkStructuredGridToBezierHexahedra.h"
#include "vtkTestErrorObserver.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"
#include "vtksys/SystemTools.hxx"

#include "bvBernstein.h"
#include "bvCatmullRom.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iostream>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <tuple>
#include <vector>

namespace
{
int Failures = 0;
#define CHECK(cond, msg)                                                                           \
  do                                                                                               \
  {                                                                                                \
    if (!(cond))                                                                                   \
    {                                                                                              \
      std::cerr << __LINE__ << ": " << msg << "\n";                                                \
      ++Failures;                                                                                  \
    }                                                                                              \
  } while (0)

std::mt19937 Rng(1993);
double Uniform()
{
  return std::uniform_real_distribution<double>(0.0, 1.0)(Rng);
}

const double AffineC[4] = { 0.7, -1.3, 2.1, 0.25 };

// A strongly warped grid with an affine field of position ("Affine") added.
vtkSmartPointer<vtkStructuredGrid> WarpedGrid(int n, double amplitude)
{
  vtkNew<vtkBezierVolumeSource> source;
  source->SetShapeToWarpedGrid();
  source->SetDimensions(n, n - 1, n - 2);
  source->SetWarpAmplitude(amplitude);
  source->Update();
  auto grid = vtkSmartPointer<vtkStructuredGrid>::New();
  grid->DeepCopy(source->GetOutput());
  vtkNew<vtkDoubleArray> affine;
  affine->SetName("Affine");
  affine->SetNumberOfTuples(grid->GetNumberOfPoints());
  for (vtkIdType p = 0; p < grid->GetNumberOfPoints(); ++p)
  {
    double x[3];
    grid->GetPoint(p, x);
    affine->SetValue(p, AffineC[0] * x[0] + AffineC[1] * x[1] + AffineC[2] * x[2] + AffineC[3]);
  }
  grid->GetPointData()->AddArray(affine);
  return grid;
}

// Evaluates position and the named array of a cell of the output at pcoords with VTK.
void Evaluate(vtkUnstructuredGrid* ug, vtkIdType cellId, const double pc[3], double x[3],
  const char* array, double* value)
{
  vtkNew<vtkGenericCell> cell;
  ug->GetCell(cellId, cell);
  std::vector<double> w(cell->GetNumberOfPoints());
  int subId = 0;
  cell->EvaluateLocation(subId, const_cast<double*>(pc), x, w.data());
  vtkDataArray* a = ug->GetPointData()->GetArray(array);
  for (int c = 0; c < a->GetNumberOfComponents(); ++c)
  {
    value[c] = 0.0;
    for (vtkIdType p = 0; p < cell->GetNumberOfPoints(); ++p)
      value[c] += w[p] * a->GetComponent(cell->GetPointId(p), c);
  }
}

// Physical gradient of a scalar array in a cell at pcoords (VTK's Derivatives).
void Gradient(
  vtkUnstructuredGrid* ug, vtkIdType cellId, const double pc[3], const char* array, double g[3])
{
  vtkNew<vtkGenericCell> cell;
  ug->GetCell(cellId, cell);
  vtkDataArray* a = ug->GetPointData()->GetArray(array);
  std::vector<double> values(cell->GetNumberOfPoints());
  for (vtkIdType p = 0; p < cell->GetNumberOfPoints(); ++p)
    values[p] = a->GetComponent(cell->GetPointId(p), 0);
  cell->Derivatives(0, const_cast<double*>(pc), values.data(), 1, g);
}

void TestCornersAndInterior()
{
  auto grid = WarpedGrid(6, 0.15);
  vtkNew<vtkStructuredGridToBezierHexahedra> filter;
  filter->SetInputData(grid);
  filter->SetTension(0.8);
  filter->Update();
  vtkUnstructuredGrid* ug = filter->GetOutput();
  int d[3];
  grid->GetDimensions(d);
  const int cd[3] = { d[0] - 1, d[1] - 1, d[2] - 1 };
  CHECK(ug->GetNumberOfCells() == grid->GetNumberOfCells(), "cell count");
  CHECK(ug->GetNumberOfPoints() ==
      static_cast<vtkIdType>(3 * cd[0] + 1) * (3 * cd[1] + 1) * (3 * cd[2] + 1),
    "shared lattice size " << ug->GetNumberOfPoints());
  CHECK(ug->GetCellType(0) == VTK_BEZIER_HEXAHEDRON, "cell type");
  vtkDataArray* degrees = ug->GetCellData()->GetHigherOrderDegrees();
  CHECK(degrees && degrees->GetNumberOfComponents() == 3 && degrees->GetComponent(0, 2) == 3,
    "HigherOrderDegrees (3,3,3)");

  // The math core's control points for the same cells.
  std::vector<vtkDataArray*> arrays = { grid->GetPointData()->GetArray("Scalars") };
  vtkBezierVolumeGridNodes nodes;
  nodes.Initialize(grid, arrays, filter);
  std::vector<double> ctrl(64 * 4), scratch;
  for (int ck = 0; ck < cd[2]; ++ck)
    for (int cj = 0; cj < cd[1]; ++cj)
      for (int ci = 0; ci < cd[0]; ++ci)
      {
        const vtkIdType cell = ci + cd[0] * (cj + cd[1] * ck);
        for (int corner = 0; corner < 8; ++corner)
        {
          const int a = corner & 1, b = (corner >> 1) & 1, c = (corner >> 2) & 1;
          const double pc[3] = { double(a), double(b), double(c) };
          double x[3], s;
          Evaluate(ug, cell, pc, x, "Scalars", &s);
          double g[3];
          const vtkIdType gp = (ci + a) + d[0] * ((cj + b) + d[1] * (ck + c));
          grid->GetPoint(gp, g);
          CHECK(vtkMath::Distance2BetweenPoints(x, g) < 1e-24, "corner position of cell " << cell);
          CHECK(std::fabs(s - grid->GetPointData()->GetArray("Scalars")->GetTuple1(gp)) < 1e-12,
            "corner data");
        }
        nodes.CellControlPoints(ci, cj, ck, 0.8, nullptr, ctrl.data(), scratch);
        for (int t = 0; t < 4; ++t)
        {
          const double pc[3] = { Uniform(), Uniform(), Uniform() };
          double x[3], s, ref[4];
          Evaluate(ug, cell, pc, x, "Scalars", &s);
          bv::EvaluateSolid(ctrl.data(), 4, pc[0], pc[1], pc[2], ref);
          for (int k = 0; k < 3; ++k)
            CHECK(std::fabs(x[k] - ref[k]) < 1e-12, "interior position vs math core");
          CHECK(std::fabs(s - ref[3]) < 1e-12, "interior data vs math core");
        }
      }

  // C1: VTK's values and physical gradients agree across shared faces.
  for (int axis = 0; axis < 3; ++axis)
    for (int t = 0; t < 40; ++t)
    {
      int c0[3] = { int(Uniform() * cd[0]), int(Uniform() * cd[1]), int(Uniform() * cd[2]) };
      c0[axis] = std::min(c0[axis], cd[axis] - 2);
      int c1[3] = { c0[0], c0[1], c0[2] };
      c1[axis]++;
      const vtkIdType id0 = c0[0] + cd[0] * (c0[1] + cd[1] * c0[2]);
      const vtkIdType id1 = c1[0] + cd[0] * (c1[1] + cd[1] * c1[2]);
      double p0[3] = { Uniform(), Uniform(), Uniform() }, p1[3];
      p0[axis] = 1.0;
      std::copy(p0, p0 + 3, p1);
      p1[axis] = 0.0;
      double x0[3], x1[3], s0, s1, g0[3], g1[3];
      Evaluate(ug, id0, p0, x0, "Scalars", &s0);
      Evaluate(ug, id1, p1, x1, "Scalars", &s1);
      Gradient(ug, id0, p0, "Scalars", g0);
      Gradient(ug, id1, p1, "Scalars", g1);
      CHECK(vtkMath::Distance2BetweenPoints(x0, x1) < 1e-24, "C0 geometry across face");
      CHECK(std::fabs(s0 - s1) < 1e-12, "C0 data across face");
      for (int k = 0; k < 3; ++k)
        CHECK(std::fabs(g0[k] - g1[k]) < 1e-8 * (1 + std::fabs(g0[k])),
          "C1 gradient across face: " << g0[k] << " vs " << g1[k]);
    }
}

// Newton on VTK's own cell map (vtkBezierHexahedron::EvaluateLocation, Jacobian by central
// differences): pcoords of physical point x in the cell, from VTK's approximate start.
bool Invert(vtkUnstructuredGrid* ug, vtkIdType cellId, const double x[3], double pc[3])
{
  vtkNew<vtkGenericCell> cell;
  ug->GetCell(cellId, cell);
  std::vector<double> w(cell->GetNumberOfPoints());
  auto map = [&](const double p[3], double y[3])
  {
    int subId = 0;
    cell->EvaluateLocation(subId, const_cast<double*>(p), y, w.data());
  };
  for (int it = 0; it < 50; ++it)
  {
    double y[3], f[3], J[3][3];
    map(pc, y);
    for (int r = 0; r < 3; ++r)
      f[r] = y[r] - x[r];
    if (vtkMath::Norm(f) < 1e-13)
      return true;
    for (int c = 0; c < 3; ++c)
    {
      double a[3] = { pc[0], pc[1], pc[2] }, b[3] = { pc[0], pc[1], pc[2] }, ya[3], yb[3];
      a[c] -= 1e-6;
      b[c] += 1e-6;
      map(a, ya);
      map(b, yb);
      for (int r = 0; r < 3; ++r)
        J[r][c] = (yb[r] - ya[r]) / 2e-6;
    }
    double delta[3];
    vtkMath::LinearSolve3x3(J, f, delta);
    for (int k = 0; k < 3; ++k)
      pc[k] -= delta[k];
  }
  return false;
}

void TestAffineAtPhysicalPoints()
{
  auto grid = WarpedGrid(7, 0.15);
  vtkNew<vtkStructuredGridToBezierHexahedra> filter;
  filter->SetInputData(grid);
  filter->Update();
  vtkUnstructuredGrid* ug = filter->GetOutput();

  // Random physical points inside the output (images of random parameters of random cells).
  vtkNew<vtkPoints> probes;
  for (int t = 0; t < 200; ++t)
  {
    const vtkIdType cell = static_cast<vtkIdType>(Uniform() * ug->GetNumberOfCells());
    const double pc[3] = { 0.05 + 0.9 * Uniform(), 0.05 + 0.9 * Uniform(), 0.05 + 0.9 * Uniform() };
    double x[3], s;
    Evaluate(ug, cell, pc, x, "Affine", &s);
    probes->InsertNextPoint(x);
  }
  vtkNew<vtkPolyData> probeSet;
  probeSet->SetPoints(probes);
  vtkNew<vtkProbeFilter> probe;
  probe->SetInputData(probeSet);
  probe->SetSourceData(ug);
  // With its default computed tolerance vtkProbeFilter (VTK 9.2) rejects every point inside
  // these higher-order cells; an explicit small tolerance makes it locate them.
  probe->SetComputeTolerance(false);
  probe->SetTolerance(1e-6);
  probe->Update();
  vtkDataArray* probed = probe->GetOutput()->GetPointData()->GetArray("Affine");
  vtkDataArray* mask = probe->GetOutput()->GetPointData()->GetArray("vtkValidPointMask");
  CHECK(probed && mask, "probe output arrays");
  int located = 0, exact = 0;
  double worstProbe = 0.0;
  for (vtkIdType p = 0; p < probes->GetNumberOfPoints(); ++p)
  {
    double x[3];
    probes->GetPoint(p, x);
    const double expect = AffineC[0] * x[0] + AffineC[1] * x[1] + AffineC[2] * x[2] + AffineC[3];
    if (!mask->GetComponent(p, 0))
      continue;
    ++located;
    // vtkProbeFilter inverts the cell map through VTK's linearised sub-hexahedra, so its value is
    // only as exact as that approximation; the exact check refines VTK's own location with Newton
    // on VTK's own shape functions.
    worstProbe = std::max(worstProbe, std::fabs(probed->GetComponent(p, 0) - expect));
    double pc[3], w[64], dist2, closest[3];
    int subId;
    const vtkIdType cellId = ug->FindCell(x, nullptr, -1, 1e-6, subId, pc, w);
    if (cellId < 0 || !Invert(ug, cellId, x, pc))
    {
      std::cerr << "no exact location for point " << p << " (cell " << cellId << ")\n";
      continue;
    }
    double y[3], s;
    Evaluate(ug, cellId, pc, y, "Affine", &s);
    (void)dist2;
    (void)closest;
    if (std::fabs(s - expect) <= 1e-9 * (1 + std::fabs(expect)))
      ++exact;
    else
      std::cerr << "affine at physical point: " << s << " vs " << expect << "\n";
  }
  CHECK(located >= 190, "vtkProbeFilter located only " << located << " of 200 points");
  CHECK(exact == located, exact << " of " << located << " located points exact to 1e-9");
  CHECK(worstProbe < 0.05, "vtkProbeFilter's approximate value off by " << worstProbe);
}

// 4. The blunt fin from ../shared/data.
int TestBluntFin(bool& skipped)
{
  const std::string dir = BEZIERVOLUME_DATA_DIR;
  const std::string xyz = dir + "/bluntfinxyz.bin", q = dir + "/bluntfinq.bin";
  if (!vtksys::SystemTools::FileExists(xyz) || !vtksys::SystemTools::FileExists(q))
  {
    std::cout << "SKIP blunt fin: " << xyz << " not found (../shared/data is absent)\n";
    skipped = true;
    return 0;
  }
  vtkNew<vtkMultiBlockPLOT3DReader> reader;
  reader->SetXYZFileName(xyz.c_str());
  reader->SetQFileName(q.c_str());
  reader->SetScalarFunctionNumber(100);
  reader->SetVectorFunctionNumber(200);
  vtkNew<vtkStructuredGridToBezierHexahedra> filter;
  filter->SetInputConnection(reader->GetOutputPort());
  filter->Update();
  auto* in = vtkStructuredGrid::SafeDownCast(reader->GetOutput()->GetBlock(0));
  auto* mb = vtkMultiBlockDataSet::SafeDownCast(filter->GetOutputDataObject(0));
  auto* out = mb ? vtkUnstructuredGrid::SafeDownCast(mb->GetBlock(0)) : nullptr;
  CHECK(in && out, "blunt fin: block 0 in and out");
  if (!in || !out)
    return 1;
  CHECK(out->GetNumberOfCells() == 37479, "blunt fin cells " << out->GetNumberOfCells());
  CHECK(out->GetNumberOfPoints() == 1042648, "blunt fin points " << out->GetNumberOfPoints());
  double bi[6], bo[6];
  in->GetBounds(bi);
  out->GetBounds(bo);
  for (int k = 0; k < 3; ++k)
  {
    const double extent = bi[2 * k + 1] - bi[2 * k];
    CHECK(
      bo[2 * k] <= bi[2 * k] + 1e-9 && bo[2 * k] >= bi[2 * k] - 0.05 * extent, "bounds min " << k);
    CHECK(bo[2 * k + 1] >= bi[2 * k + 1] - 1e-9 && bo[2 * k + 1] <= bi[2 * k + 1] + 0.05 * extent,
      "bounds max " << k);
  }
  for (int a = 0; a < in->GetPointData()->GetNumberOfArrays(); ++a)
  {
    vtkDataArray* ia = in->GetPointData()->GetArray(a);
    if (!ia)
      continue;
    vtkDataArray* oa = out->GetPointData()->GetArray(ia->GetName());
    CHECK(oa && oa->GetNumberOfComponents() == ia->GetNumberOfComponents(),
      "blunt fin array " << ia->GetName());
  }
  return 0;
}

// 5. Two pieces with one ghost layer give, merged, the control points of the whole grid.
void TestGhostPieces()
{
  vtkNew<vtkBezierVolumeSource> source;
  source->SetShapeToWarpedGrid();
  source->SetDimensions(7, 6, 9);
  source->SetWarpAmplitude(0.15);
  vtkNew<vtkStructuredGridToBezierHexahedra> filter;
  filter->SetInputConnection(source->GetOutputPort());
  filter->Update();
  std::map<std::tuple<double, double, double>, double> whole;
  vtkUnstructuredGrid* all = filter->GetOutput();
  auto collect = [](
                   vtkUnstructuredGrid* ug, std::map<std::tuple<double, double, double>, double>& m)
  {
    vtkDataArray* s = ug->GetPointData()->GetArray("Scalars");
    for (vtkIdType p = 0; p < ug->GetNumberOfPoints(); ++p)
    {
      double x[3];
      ug->GetPoint(p, x);
      m[std::make_tuple(x[0], x[1], x[2])] = s->GetTuple1(p);
    }
  };
  collect(all, whole);
  const vtkIdType wholeCells = all->GetNumberOfCells();
  std::map<std::tuple<double, double, double>, double> merged;
  vtkIdType cells = 0;
  for (int piece = 0; piece < 2; ++piece)
  {
    filter->UpdatePiece(piece, 2, 0);
    vtkUnstructuredGrid* part = filter->GetOutput();
    cells += part->GetNumberOfCells();
    collect(part, merged);
  }
  CHECK(cells == wholeCells, "pieces emitted " << cells << " cells, the whole grid " << wholeCells);
  CHECK(merged.size() == whole.size(), "merged " << merged.size() << " vs " << whole.size());
  for (const auto& kv : whole)
  {
    auto it = merged.find(kv.first);
    CHECK(it != merged.end() && it->second == kv.second, "control point differs after merging");
    if (it == merged.end() || it->second != kv.second)
      break;
  }
}

// 6. Bad input: clear messages, no crash.
void TestBadInput()
{
  vtkNew<vtkStructuredGridToBezierHexahedra> filter;
  vtkNew<vtkTest::ErrorObserver> obs;
  filter->AddObserver(vtkCommand::ErrorEvent, obs);
  filter->AddObserver(vtkCommand::WarningEvent, obs);
  filter->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, obs);

  vtkNew<vtkStructuredGrid> empty;
  filter->SetInputData(empty);
  filter->Update();
  CHECK(obs->GetError() && obs->GetErrorMessage().find("empty") != std::string::npos,
    "empty grid message: " << obs->GetErrorMessage());
  CHECK(filter->GetOutput()->GetNumberOfCells() == 0, "empty output");
  obs->Clear();

  vtkNew<vtkBezierVolumeSource> flat;
  flat->SetShapeToWarpedGrid();
  flat->SetDimensions(5, 4, 3);
  flat->Update();
  vtkNew<vtkStructuredGrid> plane;
  plane->SetDimensions(5, 1, 3);
  vtkNew<vtkPoints> pp;
  for (int i = 0; i < 15; ++i)
    pp->InsertNextPoint(i % 5, 0, i / 5);
  plane->SetPoints(pp);
  filter->SetInputData(plane);
  filter->Update();
  CHECK(obs->GetError() && obs->GetErrorMessage().find("at least 2 points") != std::string::npos,
    "2-D grid message: " << obs->GetErrorMessage());
  obs->Clear();

  // NaN coordinate at an interior node and Inf data at another: the cells touching them skip.
  auto grid = WarpedGrid(6, 0.1);
  const vtkIdType before = grid->GetNumberOfCells();
  vtkNew<vtkStructuredGrid> bad;
  bad->DeepCopy(grid);
  int d[3];
  bad->GetDimensions(d);
  const vtkIdType nanNode = 2 + d[0] * (2 + d[1] * 2);
  bad->GetPoints()->SetPoint(nanNode, std::nan(""), 0, 0);
  bad->GetPointData()->GetArray("Scalars")->SetTuple1(0, std::numeric_limits<double>::infinity());
  double keep[3];
  grid->GetPoint(nanNode, keep);
  filter->SetInputData(bad);
  filter->Update();
  CHECK(filter->GetNumberOfSkippedCells() == 9,
    "NaN/Inf: skipped " << filter->GetNumberOfSkippedCells());
  CHECK(filter->GetOutput()->GetNumberOfCells() == before - 9, "NaN/Inf: remaining cells");
  CHECK(obs->GetWarning() && obs->GetWarningMessage().find("NaN") != std::string::npos,
    "NaN warning: " << obs->GetWarningMessage());
  for (vtkIdType p = 0; p < filter->GetOutput()->GetNumberOfPoints(); ++p)
  {
    double x[3];
    filter->GetOutput()->GetPoint(p, x);
    CHECK(std::isfinite(x[0] + x[1] + x[2]), "a non-finite control point was emitted");
    if (!std::isfinite(x[0] + x[1] + x[2]))
      break;
  }
  double now[3];
  bad->GetPoint(3, now);
  grid->GetPoint(3, keep);
  CHECK(now[0] == keep[0] && now[1] == keep[1], "the input was modified");
  obs->Clear();

  // An inverted cell: swap the i = 0 and i = 1 nodes of the corner cell (a mirror image).
  vtkNew<vtkStructuredGrid> inverted;
  inverted->DeepCopy(grid);
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
    {
      const vtkIdType p0 = d[0] * (j + d[1] * k);
      double a[3], b[3];
      inverted->GetPoint(p0, a);
      inverted->GetPoint(p0 + 1, b);
      inverted->GetPoints()->SetPoint(p0, b);
      inverted->GetPoints()->SetPoint(p0 + 1, a);
    }
  filter->SetInputData(inverted);
  filter->Update();
  CHECK(filter->GetNumberOfInvertedCells() >= 1, "inverted cells counted");
  CHECK(filter->GetOutput()->GetNumberOfCells() == before, "inverted cells are kept");
  CHECK(obs->GetWarning() && obs->GetWarningMessage().find("inverted") != std::string::npos,
    "inverted warning: " << obs->GetWarningMessage());
  obs->Clear();

  // All points blanked.
  vtkNew<vtkStructuredGrid> blanked;
  blanked->DeepCopy(grid);
  for (vtkIdType p = 0; p < blanked->GetNumberOfPoints(); ++p)
    blanked->BlankPoint(p);
  filter->SetInputData(blanked);
  filter->Update();
  CHECK(filter->GetOutput()->GetNumberOfCells() == 0, "all blanked: no cells");
  CHECK(filter->GetNumberOfSkippedCells() == before, "all blanked: all skipped");
  CHECK(obs->GetWarning(), "all blanked: a warning");
  obs->Clear();

  // Degree 1: trilinear hexahedra on the grid's own nodes.
  filter->SetInputData(grid);
  filter->SetDegree(1);
  filter->Update();
  CHECK(filter->GetOutput()->GetCellType(0) == VTK_HEXAHEDRON, "degree 1 cell type");
  CHECK(filter->GetOutput()->GetNumberOfPoints() == grid->GetNumberOfPoints(), "degree 1 points");
  filter->SetDegree(2);
  CHECK(filter->GetDegree() == 3 && obs->GetWarning(), "degree 2 rounds to 3 with a warning");
}
} // namespace

namespace
{
// The mapper's lean nodes (InitializeReferences: read from the grid's arrays, directly where
// they are float or double) give the control points of the copied nodes (Initialize) bit for
// bit: float and double points, float, double, multi-component (one component or the
// magnitude) and integer scalars, a blanked node. Both give NodeValue's values as the trilinear
// path's cell corners (CellCorners).
void TestReferencedNodes()
{
  const int d[3] = { 7, 6, 5 };
  const vtkIdType n = static_cast<vtkIdType>(d[0]) * d[1] * d[2];
  for (int pointType : { VTK_FLOAT, VTK_DOUBLE })
    for (int scalarType : { VTK_FLOAT, VTK_DOUBLE, VTK_INT })
      for (int components : { 1, 3 })
        for (int component : { 0, 2, -1 })
        {
          if (components == 1 && component != 0)
            continue;
          vtkNew<vtkStructuredGrid> grid;
          grid->SetDimensions(d[0], d[1], d[2]);
          vtkNew<vtkPoints> points;
          points->SetDataType(pointType);
          vtkSmartPointer<vtkDataArray> scalars;
          scalars.TakeReference(vtkDataArray::CreateDataArray(scalarType));
          scalars->SetNumberOfComponents(components);
          scalars->SetNumberOfTuples(n);
          for (int k = 0; k < d[2]; ++k)
            for (int j = 0; j < d[1]; ++j)
              for (int i = 0; i < d[0]; ++i)
              {
                points->InsertNextPoint(i + 0.3 * std::sin(0.9 * j + 0.1),
                  j + 0.2 * std::cos(0.7 * k + i), k + 0.25 * std::sin(0.5 * i * j) + 0.01 * i);
                const vtkIdType p = i + d[0] * (j + static_cast<vtkIdType>(d[1]) * k);
                for (int c = 0; c < components; ++c)
                  scalars->SetComponent(p, c, std::floor(100.0 * Uniform()) - 30.0 + 0.125 * c);
              }
          grid->SetPoints(points);
          grid->BlankPoint(3 + d[0] * (2 + d[1] * 2));
          // The copied nodes' scalar: the component, or the magnitude as the lean nodes take it.
          vtkNew<vtkDoubleArray> one;
          one->SetNumberOfTuples(n);
          for (vtkIdType p = 0; p < n; ++p)
          {
            double m = 0.0;
            for (int c = 0; c < components; ++c)
              m += scalars->GetComponent(p, c) * scalars->GetComponent(p, c);
            one->SetValue(p, component >= 0 ? scalars->GetComponent(p, component) : std::sqrt(m));
          }
          vtkBezierVolumeGridNodes copied, lean;
          std::vector<vtkDataArray*> arrays = { one };
          CHECK(copied.Initialize(grid, arrays, nullptr) &&
              lean.InitializeReferences(grid, scalars, component, nullptr),
            "nodes initialised");
          std::vector<double> a(64 * 4), b(64 * 4), scratch;
          int cells = 0, mismatches = 0, cornerMismatches = 0;
          for (int ck = 0; ck + 1 < d[2]; ++ck)
            for (int cj = 0; cj + 1 < d[1]; ++cj)
              for (int ci = 0; ci + 1 < d[0]; ++ci)
              {
                std::fill(a.begin(), a.end(), -1.0);
                std::fill(b.begin(), b.end(), -2.0);
                const bool va =
                  copied.CellControlPoints(ci, cj, ck, 0.9, nullptr, a.data(), scratch);
                const bool vb = lean.CellControlPoints(ci, cj, ck, 0.9, nullptr, b.data(), scratch);
                cells += va ? 1 : 0;
                if (va != vb || (va && a != b))
                  ++mismatches;
                // The trilinear path's corners: NodeValue's values, in both variants.
                for (const vtkBezierVolumeGridNodes* nodes : { &copied, &lean })
                {
                  double corners[32];
                  nodes->CellCorners(ci, cj, ck, corners);
                  for (int c = 0; c < 8; ++c)
                    for (int ch = 0; ch < 4; ++ch)
                      if (corners[4 * c + ch] !=
                        nodes->NodeValue(ci + (c & 1), cj + ((c >> 1) & 1), ck + (c >> 2), ch))
                        ++cornerMismatches;
                }
              }
          CHECK(mismatches == 0,
            mismatches << " cells differ (points " << pointType << ", scalars " << scalarType
                       << " x " << components << ", component " << component << ")");
          CHECK(cornerMismatches == 0, cornerMismatches << " corner values differ from NodeValue");
          CHECK(cells > 0 && cells < (d[0] - 1) * (d[1] - 1) * (d[2] - 1),
            "the blanked node invalidates some cells, not all: " << cells);
        }
}
} // namespace

namespace
{
// The control points through the cache of the last cell (the mapper's path) are those without
// it bit for bit, on a walk from cell to cell that goes mostly along k (the cache's layers
// kept), also along i and j, jumps, crosses the grid's boundary and a blanked node's cells (the
// general path), and now and then changes the tension, the data limiter or the grid (float or
// double arrays, one cache for all).
void TestControlPointCache()
{
  const int d[3] = { 9, 8, 10 };
  const vtkIdType n = static_cast<vtkIdType>(d[0]) * d[1] * d[2];
  vtkSmartPointer<vtkStructuredGrid> grids[2];
  vtkSmartPointer<vtkDataArray> scalars[2];
  vtkBezierVolumeGridNodes nodes[2];
  for (int g = 0; g < 2; ++g)
  {
    const int type = g == 0 ? VTK_FLOAT : VTK_DOUBLE;
    grids[g] = vtkSmartPointer<vtkStructuredGrid>::New();
    grids[g]->SetDimensions(d[0], d[1], d[2]);
    vtkNew<vtkPoints> points;
    points->SetDataType(type);
    scalars[g].TakeReference(vtkDataArray::CreateDataArray(type));
    scalars[g]->SetNumberOfTuples(n);
    for (int k = 0; k < d[2]; ++k)
      for (int j = 0; j < d[1]; ++j)
        for (int i = 0; i < d[0]; ++i)
        {
          points->InsertNextPoint(i + 0.3 * std::sin(0.9 * j + 0.1 * k + g),
            j + 0.2 * std::cos(0.7 * k + i), k + 0.25 * std::sin(0.5 * i * j) + 0.01 * i);
          scalars[g]->SetTuple1(i + d[0] * (j + static_cast<vtkIdType>(d[1]) * k),
            std::floor(100.0 * Uniform()) - 30.0);
        }
    grids[g]->SetPoints(points);
    grids[g]->BlankPoint(4 + d[0] * (3 + d[1] * (6 - g)));
    CHECK(nodes[g].InitializeReferences(grids[g], scalars[g], 0, nullptr), "nodes initialised");
  }
  bv::ControlPointCache cache;
  std::vector<double> a(64 * 4), b(64 * 4), scratch;
  int cell[3] = { 3, 3, 0 }, grid = 0, limit = 0, steps = 0, kept = 0, mismatches = 0;
  double beta = 1.0;
  for (int walk = 0; walk < 12000; ++walk)
  {
    if (Uniform() < 0.02)
      grid = 1 - grid;
    if (Uniform() < 0.02)
      limit = 1 - limit;
    if (Uniform() < 0.02)
      beta = beta == 1.0 ? 0.7 : 1.0;
    const double r = Uniform();
    const int axis = r < 0.7 ? 2 : r < 0.8 ? 0 : r < 0.9 ? 1 : -1;
    if (axis < 0)
      for (int x = 0; x < 3; ++x)
        cell[x] = static_cast<int>(Uniform() * (d[x] - 1)) % (d[x] - 1);
    else
    {
      const int step = Uniform() < 0.5 ? -1 : 1;
      cell[axis] = std::min(std::max(cell[axis] + step, 0), d[axis] - 2);
    }
    const uint8_t limitChannel[4] = { 0, 0, 0, static_cast<uint8_t>(limit) };
    int side = 0;
    bool interior = true;
    for (int x = 0; x < 3; ++x)
      interior = interior && cell[x] >= 1 && cell[x] + 2 < d[x];
    if (interior &&
      cache.NextAlongK(&nodes[grid], cell[0], cell[1], cell[2], beta, limit != 0, side))
      ++kept;
    std::fill(a.begin(), a.end(), -1.0);
    std::fill(b.begin(), b.end(), -2.0);
    const bool va = nodes[grid].CellControlPoints(
      cell[0], cell[1], cell[2], beta, limitChannel, a.data(), scratch, cache);
    const bool vb = nodes[grid].CellControlPoints(
      cell[0], cell[1], cell[2], beta, limitChannel, b.data(), scratch);
    ++steps;
    if (va != vb || (va && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) != 0))
      ++mismatches;
  }
  CHECK(mismatches == 0, mismatches << " of " << steps << " cells differ with the cache");
  CHECK(kept > steps / 10, "interior cells after their neighbour along k: " << kept);
}
} // namespace

int TestStructuredGridToBezierHexahedra(int, char*[])
{
  TestCornersAndInterior();
  TestAffineAtPhysicalPoints();
  bool skipped = false;
  TestBluntFin(skipped);
  TestGhostPieces();
  TestReferencedNodes();
  TestControlPointCache();
  TestBadInput();
  std::cout << (Failures == 0 ? "all checks passed" : "checks failed: ")
            << (Failures ? std::to_string(Failures) : "") << "\n";
  return Failures == 0 ? 0 : 1;
}
