// SPDX-License-Identifier: BSD-3-Clause
// Bad input, cameras and windows (issue "Robustness"): each case checks the message, that
// nothing crashes, that the output is a finite premultiplied image in [0, 1], that the valid
// part is still rendered and that the input is not modified.
// - NaN and infinite coordinates and data; inverted and zero-volume cells; cells folding over
//   themselves (Catmull-Rom overshoot on a strongly skewed grid); one-cell-thick grids;
//   empty grids and grids with no cells; all points blanked; HigherOrderDegrees not matching
//   the point count; a non-numeric scalar array; a zero-width scalar range; an image too
//   large to allocate;
// - a camera inside the volume (cells cut by the near plane) and parallel projection, both
//   against the reference renderer; extreme zoom (cells thousands to millions of pixels wide:
//   as accurate at every zoom, the work per cell bounded by the pixels it covers); 1x1,
//   resized windows and two renderers
//   with their own viewports in one window;
// - a visibility cycle (a closed ring of twisted hexahedra), counted and resolved: its image
//   against the reference renderer.
#include "vtkBezierVolumeMapper.h"
#include "vtkBezierVolumeSource.h"
#include "vtkCamera.h"
#include "vtkCellData.h"
#include "vtkCommand.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkFloatArray.h"
#include "vtkHigherOrderHexahedron.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkStringArray.h"
#include "vtkStructuredGrid.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include "bvMapperTestUtilities.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <string>

namespace
{

const double Nan = std::numeric_limits<double>::quiet_NaN();
const double Inf = std::numeric_limits<double>::infinity();

// An n x n x n node grid over [0, 1]^3 with scalars x + y + z, edited node by node.
vtkSmartPointer<vtkStructuredGrid> Grid(
  int nx, int ny, int nz, const std::function<void(int, int, int, double*, double&)>& edit = {})
{
  auto grid = vtkSmartPointer<vtkStructuredGrid>::New();
  grid->SetDimensions(nx, ny, nz);
  vtkNew<vtkPoints> points;
  vtkNew<vtkDoubleArray> s;
  s->SetName("Scalars");
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
      {
        double x[3] = { nx > 1 ? double(i) / (nx - 1) : 0.0, ny > 1 ? double(j) / (ny - 1) : 0.0,
          nz > 1 ? double(k) / (nz - 1) : 0.0 };
        double v = (x[0] + x[1] + x[2]) / 3.0;
        if (edit)
          edit(i, j, k, x, v);
        points->InsertNextPoint(x);
        s->InsertNextValue(v);
      }
  grid->SetPoints(points);
  grid->GetPointData()->SetScalars(s);
  return grid;
}

struct Camera
{
  vtkNew<vtkCamera> C;
  Camera(double ex, double ey, double ez)
  {
    this->C->SetPosition(ex, ey, ez);
    this->C->SetFocalPoint(0.5, 0.5, 0.5);
    this->C->SetViewUp(0, 0, 1);
    this->C->SetClippingRange(0.05, 20.0);
  }
};

// Renders; checks the image is finite and premultiplied in [0, 1]; returns the summed alpha.
double Render(vtkBezierVolumeMapper* mapper, vtkCamera* camera, int size, bool& ok,
  vtkFloatArray* out = nullptr, vtkVolumeProperty* property = nullptr)
{
  auto hue = HueRampProperty(0.0, 1.0, 0.8, 0.3);
  vtkNew<vtkFloatArray> rgba, depth;
  ok = mapper->RenderImage(property ? property : hue.Get(), camera->GetModelViewTransformMatrix(),
         camera->GetProjectionTransformMatrix(1.0, -1, 1), size, size, rgba, depth) == 1;
  double sum = 0.0;
  bool valid = true;
  for (vtkIdType i = 0; i < rgba->GetNumberOfTuples(); ++i)
  {
    const float* p = rgba->GetPointer(4 * i);
    for (int k = 0; k < 4; ++k)
      valid = valid && std::isfinite(p[k]) && p[k] >= 0.f && p[k] <= 1.0001f;
    valid = valid && p[0] <= p[3] + 1e-4f && p[1] <= p[3] + 1e-4f && p[2] <= p[3] + 1e-4f;
    sum += p[3];
  }
  BVM_CHECK(valid, "image not finite / premultiplied in [0, 1]");
  if (out)
    out->DeepCopy(rgba);
  return sum;
}

void TestNonFinite()
{
  Camera cam(2.5, -2.0, 3.0);
  for (int which = 0; which < 4; ++which)
  {
    // One interior node of a 4^3-node grid (27 cells) touches 8 cells.
    auto grid = Grid(4, 4, 4,
      [which](int i, int j, int k, double* x, double& v)
      {
        if (i == 1 && j == 1 && k == 1)
          (which == 0      ? x[0]
              : which == 1 ? x[2]
                           : v) = which == 3 ? -Inf : (which == 2 ? Inf : Nan);
      });
    vtkNew<Messages> m;
    auto mapper = Mapper(grid, m);
    bool ok = false;
    const double sum = Render(mapper, cam.C, 48, ok);
    BVM_CHECK(ok && sum > 10.0, "non-finite %d: nothing rendered (%g)", which, sum);
    BVM_CHECK(mapper->GetNumberOfCellsSkipped() == 8 && m->Warning("8 cells skipped"),
      "non-finite %d: %lld skipped, warnings '%s'", which,
      static_cast<long long>(mapper->GetNumberOfCellsSkipped()), m->Warnings.c_str());
    double p[3];
    grid->GetPoint(1 + 4 + 16, p);
    const double v = grid->GetPointData()->GetScalars()->GetTuple1(1 + 4 + 16);
    BVM_CHECK(which >= 2 ? !std::isfinite(v) : !std::isfinite(p[0] + p[2]), "input modified");
  }
}

void TestInvertedAndDegenerate()
{
  Camera cam(2.5, -2.0, 3.0);
  // The k = 1 and k = 2 layers swapped: the middle layer of cells is inverted, its neighbours
  // fold. And a zero-volume layer: the k = 1 and k = 2 nodes coincide.
  struct Case
  {
    const char* Name;
    void (*Edit)(int, int, int, double*, double&);
  };
  for (const Case& c : { Case{ "inverted",
                           [](int, int, int k, double*x, double&)
                           {
                             if (k == 1 || k == 2)
                               x[2] = (3 - k) / 3.0;
                           } },
         Case{ "zero volume",
           [](int, int, int k, double*x, double&)
           {
             if (k == 2)
               x[2] = 1.0 / 3.0;
           } } })
  {
    vtkNew<Messages> m;
    auto mapper = Mapper(Grid(4, 4, 4, c.Edit), m);
    bool ok = false;
    const double sum = Render(mapper, cam.C, 48, ok);
    BVM_CHECK(ok && sum > 10.0, "%s: nothing rendered", c.Name);
    BVM_CHECK(
      m->Warning("inverted or of zero volume"), "%s: warnings '%s'", c.Name, m->Warnings.c_str());
  }
  {
    // Strongly skewed, alternating rows: tricubic cells overshoot and fold over themselves.
    auto grid = Grid(6, 6, 6,
      [](int i, int j, int k, double* x, double&)
      {
        x[0] += ((j + k) % 2 ? 0.45 : -0.45) * 0.2;
        x[1] += (i % 2 ? 0.4 : -0.4) * 0.2;
      });
    vtkNew<Messages> m;
    auto mapper = Mapper(grid, m);
    bool ok = false;
    const double sum = Render(mapper, cam.C, 48, ok);
    BVM_CHECK(ok && sum > 10.0, "folded: nothing rendered");
    BVM_CHECK(mapper->GetNumberOfCellsRendered() == 125, "folded: %lld cells rendered",
      static_cast<long long>(mapper->GetNumberOfCellsRendered()));
  }
}

void TestThinAndEmpty()
{
  Camera cam(2.5, -2.0, 3.0);
  vtkNew<Messages> m;
  bool ok = false;
  {
    auto mapper = Mapper(Grid(5, 5, 2), m); // one cell thick: renders
    BVM_CHECK(Render(mapper, cam.C, 32, ok) > 1.0 && ok && mapper->GetNumberOfCellsRendered() == 16,
      "one-cell-thick grid: %lld cells",
      static_cast<long long>(mapper->GetNumberOfCellsRendered()));
  }
  m->Clear();
  {
    auto mapper = Mapper(Grid(5, 5, 1), m); // 2-D
    Render(mapper, cam.C, 16, ok);
    BVM_CHECK(!ok && !m->Errors.empty(), "2-D grid: rendered or no error");
  }
  m->Clear();
  {
    vtkNew<vtkStructuredGrid> empty;
    auto mapper = Mapper(empty, m);
    Render(mapper, cam.C, 16, ok);
    BVM_CHECK(!ok && !m->Errors.empty(), "empty grid: rendered or no error");
  }
  m->Clear();
  {
    vtkNew<vtkUnstructuredGrid> ug; // points and scalars, no cells
    vtkNew<vtkPoints> points;
    points->InsertNextPoint(0, 0, 0);
    vtkNew<vtkDoubleArray> s;
    s->InsertNextValue(0.0);
    ug->SetPoints(points);
    ug->GetPointData()->SetScalars(s);
    auto mapper = Mapper(ug, m);
    Render(mapper, cam.C, 16, ok);
    BVM_CHECK(!ok && m->Error("no cells"), "no cells: '%s'", m->Errors.c_str());
  }
  m->Clear();
  {
    auto grid = Grid(3, 3, 3);
    for (vtkIdType p = 0; p < grid->GetNumberOfPoints(); ++p)
      grid->BlankPoint(p);
    auto mapper = Mapper(grid, m);
    const double sum = Render(mapper, cam.C, 16, ok);
    BVM_CHECK(
      sum == 0.0 && m->Warning("8 cells skipped") && mapper->GetNumberOfCellsRendered() == 0,
      "all blanked: alpha %g, warnings '%s'", sum, m->Warnings.c_str());
  }
}

void TestBadArrays()
{
  Camera cam(2.5, -2.0, 3.0);
  vtkNew<Messages> m;
  bool ok = false;
  {
    // Two Bezier hexahedra of degree 2 (27 points each); the second claims degree 3.
    vtkNew<vtkUnstructuredGrid> ug;
    vtkNew<vtkPoints> points;
    vtkNew<vtkDoubleArray> s;
    const int order[3] = { 2, 2, 2 };
    vtkNew<vtkIntArray> degrees;
    degrees->SetName("HigherOrderDegrees");
    degrees->SetNumberOfComponents(3);
    for (int cell = 0; cell < 2; ++cell)
    {
      vtkIdType ids[27];
      for (int k = 0; k <= 2; ++k)
        for (int j = 0; j <= 2; ++j)
          for (int i = 0; i <= 2; ++i)
          {
            const vtkIdType id = points->InsertNextPoint(cell * 1.5 + i / 2.0, j / 2.0, k / 2.0);
            s->InsertNextValue((i + j + k) / 6.0);
            ids[vtkHigherOrderHexahedron::PointIndexFromIJK(i, j, k, order)] = id;
          }
      ug->InsertNextCell(VTK_BEZIER_HEXAHEDRON, 27, ids);
      degrees->InsertNextTuple3(cell == 0 ? 2 : 3, cell == 0 ? 2 : 3, cell == 0 ? 2 : 3);
    }
    ug->SetPoints(points);
    ug->GetPointData()->SetScalars(s);
    ug->GetCellData()->SetHigherOrderDegrees(degrees);
    auto mapper = Mapper(ug, m);
    const double sum = Render(mapper, cam.C, 32, ok);
    BVM_CHECK(ok && sum > 1.0 && mapper->GetNumberOfCellsRendered() == 1 &&
        m->Warning("not matching their point count"),
      "degrees mismatch: %lld cells, warnings '%s'",
      static_cast<long long>(mapper->GetNumberOfCellsRendered()), m->Warnings.c_str());
  }
  m->Clear();
  {
    // A string array selected as the scalars.
    auto grid = Grid(3, 3, 3);
    vtkNew<vtkStringArray> names;
    names->SetName("Names");
    names->SetNumberOfValues(grid->GetNumberOfPoints());
    grid->GetPointData()->AddArray(names);
    auto mapper = Mapper(grid, m);
    mapper->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "Names");
    Render(mapper, cam.C, 16, ok);
    BVM_CHECK(!ok && !m->Errors.empty(), "string scalars: rendered or no error");
    m->Clear();
    mapper->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "Missing");
    Render(mapper, cam.C, 16, ok);
    BVM_CHECK(!ok && !m->Errors.empty(), "missing array: rendered or no error");
  }
  m->Clear();
  {
    // Constant data: a zero-width range.
    auto grid = Grid(3, 3, 3, [](int, int, int, double*, double& v) { v = 0.7; });
    auto mapper = Mapper(grid, m);
    const double sum = Render(mapper, cam.C, 32, ok);
    BVM_CHECK(ok && sum > 1.0 && m->Errors.empty(), "constant data: alpha %g, errors '%s'", sum,
      m->Errors.c_str());
  }
#ifndef BEZIERVOLUME_SANITIZE
  m->Clear();
  {
    // An image too large to allocate: an error, nothing drawn, no crash.
    auto mapper = Mapper(Grid(3, 3, 3), m);
    vtkNew<vtkFloatArray> rgba;
    const int big = 2000000;
    BVM_CHECK(
      mapper->RenderImage(HueRampProperty(0, 1, 0.5, 1), cam.C->GetModelViewTransformMatrix(),
        cam.C->GetProjectionTransformMatrix(1.0, -1, 1), big, big, rgba, nullptr) == 0 &&
        m->Error("Cannot allocate"),
      "huge image: errors '%s'", m->Errors.c_str());
    // The mapper still works afterwards.
    BVM_CHECK(Render(mapper, cam.C, 16, ok) > 0.1 && ok, "no render after the allocation failure");
  }
#else
  std::printf("huge image case skipped: AddressSanitizer aborts on allocation failure\n");
#endif
}

void TestCameras()
{
  vtkNew<vtkBezierVolumeSource> source;
  source->SetShapeToWarpedGrid();
  source->SetDimensions(6, 6, 6);
  source->Update();
  vtkNew<Messages> m;
  struct Case
  {
    const char* Name;
    double Eye[3];
    bool Parallel;
    double MinPsnr;
  };
  // Inside: cells cut by the near plane are clipped crudely (documented), hence the lower bar.
  for (const Case& c : { Case{ "inside", { 0.45, 0.4, 0.55 }, false, 25.0 },
         Case{ "parallel", { 2.5, -2.0, 3.0 }, true, 40.0 } })
  {
    Camera cam(c.Eye[0], c.Eye[1], c.Eye[2]);
    cam.C->SetParallelProjection(c.Parallel);
    cam.C->SetParallelScale(0.9);
    cam.C->SetClippingRange(0.01, 10.0);
    if (!c.Parallel)
      cam.C->SetFocalPoint(1.0, 1.0, 0.5);
    vtkNew<vtkFloatArray> fd, ref;
    auto mapper = Mapper(source->GetOutput(), m);
    bool ok = false;
    const double sum = Render(mapper, cam.C, 64, ok, fd);
    BVM_CHECK(ok && sum > 10.0, "%s: nothing rendered", c.Name);
    mapper->SetRenderMethodToReference();
    Render(mapper, cam.C, 64, ok, ref);
    const double psnr = RgbPsnr(fd, ref);
    std::printf("%s camera: PSNR %.1f dB against the reference\n", c.Name, psnr);
    BVM_CHECK(psnr >= c.MinPsnr, "%s: PSNR %.1f dB", c.Name, psnr);
  }
  {
    // Extreme zoom: view angles of 0.05 down to 0.000005 degrees, cells from thousands to
    // millions of pixels wide. The part of a cell within the image keeps its density (at most
    // MaximumStepsPerAxis steps across the image), so the image stays as close to the reference
    // at every zoom, and the work per cell is bounded by the pixels it covers: at most
    // MaximumStepsPerAxis sheets, each evaluated over the image only (one thread: one screen
    // band, and the tiles' overhang dominates: at most 8 samples per pixel and sheet).
    // Capping the steps per cell instead gave 22.4 M samples and 48.7 dB at 0.05 (now 6.6 M,
    // 48.8 dB, and 0.5-0.7 M samples, 58.8 dB deeper in).
    Camera cam(2.5, -2.0, 3.0);
    auto mapper = Mapper(source->GetOutput(), m);
    const int steps = 64, size = 32;
    mapper->SetMaximumStepsPerAxis(steps);
    mapper->SetNumberOfThreads(1);
    for (double angle : { 0.05, 0.0005, 0.000005 })
    {
      cam.C->SetViewAngle(angle);
      bool ok = false;
      vtkNew<vtkFloatArray> fd, ref;
      mapper->SetRenderMethodToForwardDifferences();
      Render(mapper, cam.C, size, ok, fd);
      const long long samples = mapper->GetNumberOfSamples();
      const long long cells = mapper->GetNumberOfCellsRendered();
      const double bound = 8.0 * cells * steps * size * size;
      BVM_CHECK(ok && cells > 0 && samples <= bound, "zoom %g: %lld samples for %lld cells", angle,
        samples, cells);
      mapper->SetRenderMethodToReference();
      Render(mapper, cam.C, size, ok, ref);
      BVM_CHECK(ok, "zoom %g: the reference failed", angle);
      const double psnr = RgbPsnr(fd, ref);
      std::printf("zoom camera (view angle %g): %lld samples in %lld cells, PSNR %.1f dB against "
                  "the reference\n",
        angle, samples, cells, psnr);
      BVM_CHECK(psnr >= 45.0, "zoom %g: PSNR %.1f dB", angle, psnr);
    }
  }
  BVM_CHECK(m->Errors.empty(), "camera errors: '%s'", m->Errors.c_str());
}

// A closed ring of 8 linear hexahedra around the z axis whose faces between neighbours are
// twisted by half a cell from bottom to top: seen from above, each cell is partly in front of
// the next all the way round, a visibility cycle of all 8 (no order of the cells is right at
// every pixel). The cycle is counted and resolved (segments sorted per pixel), so the image
// matches the reference renderer; MinZ, which has no such resolution, does not.
void TestVisibilityCycle()
{
  const int n = 8;
  const double twist = 0.5 * 2.0 * M_PI / n, r[2] = { 0.4, 1.0 }, h = 0.6;
  auto ring = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> points;
  vtkNew<vtkDoubleArray> s;
  s->SetName("Scalars");
  for (int a = 0; a < n; ++a)
    for (int iz = 0; iz < 2; ++iz)
      for (int ir = 0; ir < 2; ++ir)
      {
        const double th = 2.0 * M_PI * a / n + twist * iz;
        points->InsertNextPoint(r[ir] * std::cos(th), r[ir] * std::sin(th), h * iz);
        s->InsertNextValue(0.5 + 0.5 * std::cos(2.0 * th) * (0.6 + 0.4 * ir));
      }
  ring->SetPoints(points);
  ring->GetPointData()->SetScalars(s);
  auto id = [n](int a, int iz, int ir) { return vtkIdType(4 * (a % n) + 2 * iz + ir); };
  for (int a = 0; a < n; ++a)
  {
    // VTK's hexahedron: bottom quad (0-3) then top quad (4-7), same winding.
    const vtkIdType hex[8] = { id(a, 0, 0), id(a, 0, 1), id(a + 1, 0, 1), id(a + 1, 0, 0),
      id(a, 1, 0), id(a, 1, 1), id(a + 1, 1, 1), id(a + 1, 1, 0) };
    ring->InsertNextCell(VTK_HEXAHEDRON, 8, hex);
  }
  vtkNew<Messages> m;
  for (bool parallel : { false, true })
  {
    vtkNew<vtkCamera> cam;
    cam->SetPosition(0.4, -0.3, 3.0);
    cam->SetFocalPoint(0.0, 0.0, 0.3);
    cam->SetViewUp(0, 1, 0);
    cam->SetViewAngle(45.0);
    cam->SetParallelProjection(parallel);
    cam->SetParallelScale(1.1);
    cam->SetClippingRange(0.1, 10.0);
    auto property = HueRampProperty(0.0, 1.0, 0.9, 0.15);
    vtkNew<vtkFloatArray> fd, minz, ref;
    auto mapper = Mapper(ring, m);
    bool ok[3] = { false, false, false };
    mapper->SetNumberOfThreads(3);
    const double sum = Render(mapper, cam, 96, ok[0], fd, property);
    const vtkIdType inCycles = mapper->GetNumberOfCellsInCycles();
    // Threads hand rows over between batches of cells, never inside a cycle: the one-thread
    // image, bit for bit.
    vtkNew<vtkFloatArray> one;
    bool okOne = false;
    mapper->SetNumberOfThreads(1);
    Render(mapper, cam, 96, okOne, one, property);
    double worst = 0.0;
    for (vtkIdType i = 0; i < one->GetNumberOfValues(); ++i)
      worst = std::max(worst, std::fabs(double(one->GetValue(i)) - fd->GetValue(i)));
    BVM_CHECK(okOne && worst == 0.0, "twisted ring: 3 threads differ from 1 by %g", worst);
    mapper->SetSortModeToMinZ();
    Render(mapper, cam, 96, ok[1], minz, property);
    mapper->SetRenderMethodToReference();
    Render(mapper, cam, 96, ok[2], ref, property);
    BVM_CHECK(ok[0] && ok[1] && ok[2] && sum > 10.0, "twisted ring: a render failed");
    const double psnr = RgbPsnr(fd, ref), psnrMinZ = RgbPsnr(minz, ref);
    std::printf("twisted ring (%s): %lld cells in cycles; PSNR %.1f dB against the reference "
                "(MinZ order: %.1f dB)\n",
      parallel ? "parallel" : "perspective", static_cast<long long>(inCycles), psnr, psnrMinZ);
    BVM_CHECK(inCycles == n, "twisted ring: %lld cells in cycles, expected %d",
      static_cast<long long>(inCycles), n);
    BVM_CHECK(psnr >= 40.0, "twisted ring: PSNR %.1f dB against the reference", psnr);
    BVM_CHECK(psnrMinZ < psnr - 6.0, "twisted ring: MinZ order %.1f dB, cycle resolution %.1f dB",
      psnrMinZ, psnr);
  }
  BVM_CHECK(m->Errors.empty(), "cycle errors: '%s'", m->Errors.c_str());
}

void TestWindows()
{
  vtkNew<vtkBezierVolumeSource> source;
  source->SetShapeToWarpedGrid();
  source->SetDimensions(5, 5, 5);
  auto property = HueRampProperty(0.0, 1.5, 0.8, 0.3);
  vtkNew<vtkRenderWindow> win;
  win->SetMultiSamples(0);
  vtkNew<Messages> m;
  vtkNew<vtkBezierVolumeMapper> mappers[2];
  vtkNew<vtkRenderer> renderers[2];
  vtkNew<vtkVolume> volumes[2];
  for (int r = 0; r < 2; ++r)
  {
    mappers[r]->SetInputConnection(source->GetOutputPort());
    mappers[r]->AddObserver(vtkCommand::ErrorEvent, m);
    mappers[r]->AutoAdjustSampleDistancesOff();
    volumes[r]->SetMapper(mappers[r]);
    volumes[r]->SetProperty(property);
    renderers[r]->AddVolume(volumes[r]);
    renderers[r]->SetViewport(0.5 * r, 0.0, 0.5 * (r + 1), 1.0);
    win->AddRenderer(renderers[r]);
    renderers[r]->GetActiveCamera()->SetPosition(2.5 - 4.0 * r, -2.0, 3.0);
    renderers[r]->GetActiveCamera()->SetFocalPoint(0.5, 0.5, 0.5);
    renderers[r]->ResetCamera();
  }
  for (const std::array<int, 2>& size :
    { std::array<int, 2>{ 1, 1 }, std::array<int, 2>{ 96, 48 }, std::array<int, 2>{ 40, 30 } })
  {
    win->SetSize(size[0], size[1]);
    win->Render();
    vtkNew<vtkUnsignedCharArray> pixels;
    win->GetRGBACharPixelData(0, 0, size[0] - 1, size[1] - 1, 0, pixels);
    BVM_CHECK(pixels->GetNumberOfTuples() == size[0] * size[1], "window %dx%d: wrong pixel count",
      size[0], size[1]);
    if (size[0] > 1)
      for (int r = 0; r < 2; ++r)
        BVM_CHECK(mappers[r]->GetNumberOfCellsRendered() > 0,
          "window %dx%d: renderer %d drew nothing", size[0], size[1], r);
  }
  BVM_CHECK(m->Errors.empty(), "window errors: '%s'", m->Errors.c_str());
}
} // namespace

int TestBezierVolumeMapperRobustness(int, char*[])
{
  TestNonFinite();
  TestInvertedAndDegenerate();
  TestThinAndEmpty();
  TestBadArrays();
  TestCameras();
  TestVisibilityCycle();
#ifndef BEZIERVOLUME_SANITIZE
  TestWindows();
#else
  // Mesa's GL driver (dlopen'ed, unloaded at exit) leaks 112 bytes when these windows are
  // resized down to 1x1; LeakSanitizer can only name it "<unknown module>".
  std::printf("window cases skipped: LeakSanitizer reports the GL driver's own leak\n");
#endif
  return MapperTestFailures() == 0 ? 0 : 1;
}
