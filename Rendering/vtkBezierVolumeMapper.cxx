// SPDX-License-Identifier: BSD-3-Clause
#include "vtkBezierVolumeMapper.h"

#include "vtkBezierVolumeGridNodes.h"
#include "vtkBezierVolumeThreads.h"

#include "vtkBoundingBox.h"
#include "vtkCamera.h"
#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkColorTransferFunction.h"
#include "vtkCommand.h"
#include "vtkCompositeDataIterator.h"
#include "vtkCompositeDataSet.h"
#include "vtkDataArray.h"
#include "vtkDataObject.h"
#include "vtkDoubleArray.h"
#include "vtkFloatArray.h"
#include "vtkHigherOrderHexahedron.h"
#include "vtkInformation.h"
#include "vtkMath.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLState.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkRayCastImageDisplayHelper.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSMPThreadLocal.h"
#include "vtkSMPTools.h"
#include "vtkStructuredGrid.h"
#include "vtkTimerLog.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include "bvBernstein.h"
#include "bvCatmullRom.h"
#include "bvCellRenderer.h"
#include "bvOpacity.h"
#include "bvReferenceIntegrator.h"
#include "bvVisibility.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <type_traits>
#include <unordered_map>
#include <vector>

vtkStandardNewMacro(vtkBezierVolumeMapper);

namespace
{
glm::dmat4 ToGlm(vtkMatrix4x4* m)
{
  glm::dmat4 g(1.0);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      g[c][r] = m->GetElement(r, c);
  return g;
}

// Steps of the depth keys of the topological order over the frame's depth range, within a
// step bricks of DepthKeyTile^3 cells (bv::QuantizeKeys, bv::TileKeys: why the order is as
// good). Measured on two threads (harness, interleaved rounds, the fastest of each): 256
// steps alone took the 128^3 grid's frame 12% below the exact keys (1024 or 4096 steps 8%);
// in bricks, 16 or 32 steps of 8^3 or 16^3 cells 9-11% below 256 steps alone (blunt fin 4%,
// 64 steps less), 256 steps in bricks little (a step is then about a cell deep, each brick's
// cells in many steps). 16 steps misordered a few rays of the multiblock test's annulus,
// which leave its hole and enter it again (60.7 dB against the reference, 61.9 with exact
// keys, 256 or 32 steps): 32.
constexpr int DepthKeySteps = 32;
constexpr int DepthKeyTile = 16;

// The faces of a VTK hexahedron by corner index, in the order -i, +i, -j, +j, -k, +k.
const int HexFaces[6][4] = { { 0, 4, 7, 3 }, { 1, 2, 6, 5 }, { 0, 1, 5, 4 }, { 3, 7, 6, 2 },
  { 0, 3, 2, 1 }, { 4, 5, 6, 7 } };

struct FaceKey
{
  std::array<vtkIdType, 4> Ids;
  bool operator==(const FaceKey& o) const { return this->Ids == o.Ids; }
};
struct FaceKeyHash
{
  size_t operator()(const FaceKey& k) const
  {
    size_t h = 1469598103934665603ull;
    for (vtkIdType id : k.Ids)
      h = (h ^ static_cast<size_t>(id)) * 1099511628211ull;
    return h;
  }
};

// A cell's screen box in 8 bytes (images up to 32767 pixels a side).
struct CompactRect
{
  int16_t X0 = 0, Y0 = 0, X1 = 0, Y1 = 0;
  CompactRect() = default;
  explicit CompactRect(const bv::PixelRect& r)
  {
    auto clamp = [](int v) { return static_cast<int16_t>(std::min(std::max(v, 0), 32767)); };
    this->X0 = clamp(r.X0);
    this->Y0 = clamp(r.Y0);
    this->X1 = clamp(r.X1);
    this->Y1 = clamp(r.Y1);
  }
  bv::PixelRect Rect() const { return bv::PixelRect{ this->X0, this->Y0, this->X1, this->Y1 }; }
};

double Milliseconds(double t0)
{
  return 1000.0 * (vtkTimerLog::GetUniversalTime() - t0);
}
} // namespace

//------------------------------------------------------------------------------
namespace
{
// One dataset of the input (the input itself, or one leaf of a composite input): its cache,
// rebuilt when the dataset, its scalars or the scalar selection change.
struct vtkBezierVolumeBlock
{
  vtkDataSet* Input = nullptr;
  vtkMTimeType InputTime = 0;
  vtkDataArray* Scalars = nullptr;
  vtkMTimeType ScalarsTime = 0;
  int Component = -2;   // -1 magnitude
  vtkIdType Offset = 0; // its first cell in the mapper's numbering
  double Range[2] = { 0.0, 1.0 };
  int SmallestCellCount = 1;

  bool Structured = false;
  // Structured input.
  vtkBezierVolumeGridNodes Nodes;
  int Cells[3] = { 0, 0, 0 };

  // Unstructured input: renderable cells, their degrees, face neighbours (-1: none).
  vtkUnstructuredGrid* Grid = nullptr;
  std::vector<vtkIdType> CellIds;
  std::vector<std::array<uint8_t, 3>> Degrees;
  std::vector<vtkIdType> Neighbours; // 6 per renderable cell
  // Per face of a renderable cell: the neighbour's face meeting it when the two share all of
  // the face's points (the same face net), else -1.
  std::vector<int8_t> FaceBack;
  std::vector<double> PointScalars;

  vtkIdType NumberOfCells() const
  {
    return this->Structured
      ? static_cast<vtkIdType>(this->Cells[0]) * this->Cells[1] * this->Cells[2]
      : static_cast<vtkIdType>(this->CellIds.size());
  }

  size_t MemorySize() const
  {
    return this->Nodes.GetMemorySize() + this->CellIds.capacity() * sizeof(vtkIdType) +
      this->Degrees.capacity() * 3 + this->Neighbours.capacity() * sizeof(vtkIdType) +
      this->FaceBack.capacity() + this->PointScalars.capacity() * sizeof(double);
  }

  /// The neighbour of (local) cell c through face f (0 -i, 1 +i, 2 -j, 3 +j, 4 -k, 5 +k for
  /// structured cells, HexFaces for unstructured ones) in this block, -1 where none.
  int64_t Neighbour(int64_t c, int f) const
  {
    return this->Structured ? bv::StructuredNeighbour(this->Cells, c, f)
                            : static_cast<int64_t>(this->Neighbours[6 * c + f]);
  }

  /// The position of node (i, j, k) of structured input.
  glm::dvec3 NodePoint(int i, int j, int k) const
  {
    double x[3];
    this->Nodes.NodePosition(i, j, k, x);
    return glm::dvec3(x[0], x[1], x[2]);
  }

  /// The 8 corners (VTK hexahedron order) of local cell c.
  void Corners(vtkIdType c, glm::dvec3 corner[8]) const
  {
    if (this->Structured)
    {
      const int ci = static_cast<int>(c % this->Cells[0]);
      const int cj = static_cast<int>((c / this->Cells[0]) % this->Cells[1]);
      const int ck =
        static_cast<int>(c / (static_cast<vtkIdType>(this->Cells[0]) * this->Cells[1]));
      for (int v = 0; v < 8; ++v)
      {
        const int i = ci + ((v == 1 || v == 2 || v == 5 || v == 6) ? 1 : 0);
        const int j = cj + ((v == 2 || v == 3 || v == 6 || v == 7) ? 1 : 0);
        const int k = ck + (v >= 4 ? 1 : 0);
        corner[v] = this->NodePoint(i, j, k);
      }
      return;
    }
    const vtkIdType* pts = nullptr;
    vtkIdType npts = 0;
    this->Grid->GetCellPoints(this->CellIds[c], npts, pts);
    vtkPoints* points = this->Grid->GetPoints();
    for (int v = 0; v < 8; ++v)
    {
      double x[3];
      points->GetPoint(pts[v], x);
      corner[v] = glm::dvec3(x[0], x[1], x[2]);
    }
  }

  /// 64 control points (x, y, z, scalar) of local cell c. False when the cell is skipped.
  /// With a cache (structured blocks, tricubic), a neighbour along k of the last cell built
  /// through it reuses three of its node layers.
  bool ControlPoints(vtkIdType c, bool trilinear, double beta, bool limit, double* out,
    std::vector<double>& scratch, bv::ControlPointCache* cache = nullptr) const
  {
    if (this->Structured)
    {
      const int ci = static_cast<int>(c % this->Cells[0]);
      const int cj = static_cast<int>((c / this->Cells[0]) % this->Cells[1]);
      const int ck =
        static_cast<int>(c / (static_cast<vtkIdType>(this->Cells[0]) * this->Cells[1]));
      if (!this->Nodes.IsCellEmitted(ci, cj, ck))
        return false;
      if (trilinear)
      {
        double corners[8 * 4];
        this->Nodes.CellCorners(ci, cj, ck, corners);
        bv::TrilinearToCubic(corners, 4, out);
        return true;
      }
      const uint8_t limitChannel[4] = { 0, 0, 0, static_cast<uint8_t>(limit ? 1 : 0) };
      return cache
        ? this->Nodes.CellControlPoints(ci, cj, ck, beta, limitChannel, out, scratch, *cache)
        : this->Nodes.CellControlPoints(ci, cj, ck, beta, limitChannel, out, scratch);
    }
    const vtkIdType id = this->CellIds[c];
    const vtkIdType* pts = nullptr;
    vtkIdType npts = 0;
    this->Grid->GetCellPoints(id, npts, pts);
    const std::array<uint8_t, 3>& d = this->Degrees[c];
    const int order[3] = { d[0], d[1], d[2] };
    scratch.resize(static_cast<size_t>(d[0] + 1) * (d[1] + 1) * (d[2] + 1) * 4);
    vtkPoints* points = this->Grid->GetPoints();
    for (int k = 0; k <= d[2]; ++k)
      for (int j = 0; j <= d[1]; ++j)
        for (int i = 0; i <= d[0]; ++i)
        {
          const int local = vtkHigherOrderHexahedron::PointIndexFromIJK(i, j, k, order);
          const vtkIdType pid = pts[local];
          double* o = &scratch[4 * (i + (d[0] + 1) * (j + static_cast<size_t>(d[1] + 1) * k))];
          points->GetPoint(pid, o);
          o[3] = this->PointScalars[pid];
        }
    bv::ElevateSolidToCubic(scratch.data(), order, 4, out);
    return true;
  }

  /// Builds the cache of input with scalars (component, or -1 magnitude). False (after an
  /// error message prefixed by `name`) when the dataset has nothing to render.
  bool Prepare(vtkDataSet* input, vtkDataArray* scalars, int component, const std::string& name,
    vtkObject* self);
};
} // namespace

//------------------------------------------------------------------------------
// The input cache (all blocks, and the faces joining them) and the per-frame cell state: depth
// key, screen box, activity, face order. Cells are numbered block after block.
class vtkBezierVolumeMapper::vtkInternals
{
public:
  // What the cache was built from.
  vtkDataObject* Input = nullptr;
  vtkMTimeType InputTime = 0;
  bool Valid = false;

  std::vector<std::unique_ptr<vtkBezierVolumeBlock>> Blocks;
  double Range[2] = { 0.0, 1.0 };
  double Bounds[6] = { 0.0, 0.0, 0.0, 0.0, 0.0, 0.0 };
  int SmallestCellCount = 1;
  // Boundary faces of two cells (of two blocks, or across a seam of one) whose corners
  // coincide: face ids 6 c + f of both, and the neighbour of each through it.
  std::vector<std::array<int64_t, 2>> Joins;
  std::unordered_map<int64_t, int64_t> Joined;

  // Per frame.
  bv::Frame Frame;
  std::vector<unsigned char> Image;
  std::vector<float> Key;
  std::vector<CompactRect> Box;
  std::vector<uint8_t> Active, Front, Behind;
  std::vector<int64_t> Order;
  std::vector<uint8_t> Cycle; // bv::CycleMark of each position of Order
  // The compositing time of each image row in the last frame on more than one thread (its
  // batches' times spread over their cells' rows), for the next frame's bands: empty when
  // there is none (or none of this height).
  std::vector<double> RowCost;
  // A compositing thread's renderer, its stores of faces kept for neighbours and its scratch,
  // kept from frame to frame (made anew for each frame, their memory was allocated, zeroed and
  // first touched each frame: page faults and the rings' zeroing, 5% of a two-thread LOx post
  // frame here).
  // A renderer not used for more than IdleFrames frames in a row (the user lowered
  // NumberOfThreads) is freed: frames that alternate thread counts keep theirs, and memory
  // follows the threads in use.
  struct Worker
  {
    bv::CellRenderer Renderer;
    std::vector<double> Scratch;
    bv::ControlPointCache ControlCache; // the last cached cell's passes (reset each frame)
    uint64_t LastFrame = 0;             // the frame (Frames) that used it last
  };
  std::vector<std::unique_ptr<Worker>> Workers;
  uint64_t Frames = 0; // frames composited by the workers
  static constexpr size_t MaxWorkerPixelBytes = size_t(16) << 20;
  static constexpr uint64_t IdleFrames = 8;

  vtkIdType NumberOfCells() const
  {
    return this->Blocks.empty()
      ? 0
      : this->Blocks.back()->Offset + this->Blocks.back()->NumberOfCells();
  }

  /// The block holding cell c.
  const vtkBezierVolumeBlock& BlockOf(int64_t c) const
  {
    if (this->Blocks.size() == 1)
      return *this->Blocks[0];
    auto it = std::upper_bound(this->Blocks.begin(), this->Blocks.end(), c,
      [](int64_t v, const std::unique_ptr<vtkBezierVolumeBlock>& b) { return v < b->Offset; });
    return **(it - 1);
  }

  /// The neighbour of cell c through its face f, in its block or joined; -1 where none.
  int64_t Neighbour(int64_t c, int f) const
  {
    const vtkBezierVolumeBlock& b = this->BlockOf(c);
    const int64_t m = b.Neighbour(c - b.Offset, f);
    if (m >= 0)
      return m + b.Offset;
    if (this->Joined.empty())
      return -1;
    auto it = this->Joined.find(6 * c + f);
    return it == this->Joined.end() ? -1 : it->second;
  }

  /// The ids of cell c's six faces for the renderer (bv::CellRenderer::RenderCell): 6 m + g
  /// for the face g of the lower-numbered cell m of the two sharing it in its block (between
  /// unstructured cells, when both share all of its points); NotShared where it has no
  /// neighbour; UnknownFace (keyed by its control net) otherwise (faces joined across blocks or
  /// seams, unstructured cells paired by their corners only).
  void FaceIds(int64_t c, int64_t ids[6]) const
  {
    const vtkBezierVolumeBlock& b = this->BlockOf(c);
    const int64_t local = c - b.Offset;
    auto outside = [&](int f)
    {
      return this->Joined.empty() || this->Joined.find(6 * c + f) == this->Joined.end()
        ? bv::CellRenderer::NotShared
        : bv::CellRenderer::UnknownFace;
    };
    if (b.Structured)
    {
      // A structured neighbour through face f meets it with its face f ^ 1, and no other.
      const int64_t ni = b.Cells[0], nij = ni * b.Cells[1];
      const int64_t ijk[3] = { local % ni, (local / ni) % b.Cells[1], local / nij };
      const int64_t stride[3] = { 1, ni, nij };
      for (int f = 0; f < 6; ++f)
      {
        const int axis = f / 2;
        const bool up = (f & 1) != 0;
        if (up ? ijk[axis] + 1 >= b.Cells[axis] : ijk[axis] == 0)
          ids[f] = outside(f);
        else
          ids[f] = up ? 6 * c + f : 6 * (c - stride[axis]) + (f ^ 1);
      }
      return;
    }
    // Unstructured neighbours are paired by their four corners; those sharing all of the face's
    // points have the same face net (FaceBack), the others (a linear hexahedron next to a
    // Bezier one, Bezier cells not sharing their inner face points) are keyed by their nets.
    for (int f = 0; f < 6; ++f)
    {
      const int64_t m = b.Neighbour(local, f);
      const int g = m < 0 ? -1 : b.FaceBack[static_cast<size_t>(6 * local + f)];
      if (m < 0)
        ids[f] = outside(f);
      else if (g < 0)
        ids[f] = bv::CellRenderer::UnknownFace;
      else
        ids[f] = local < m ? 6 * c + f : 6 * (m + b.Offset) + g;
    }
  }

  /// 64 control points (x, y, z, scalar) of cell c. False when the cell is skipped.
  bool ControlPoints(vtkIdType c, bool trilinear, double beta, bool limit, double* out,
    std::vector<double>& scratch, bv::ControlPointCache* cache = nullptr) const
  {
    const vtkBezierVolumeBlock& b = this->BlockOf(c);
    return b.ControlPoints(c - b.Offset, trilinear, beta, limit, out, scratch, cache);
  }

  /// Finds the boundary faces of the cells (no neighbour in their block) whose four distinct
  /// corners coincide exactly with one other such face, and joins the two cells.
  void JoinFaces();

  /// Front/behind face masks of every cell for the viewer (the topological sort's input).
  void FaceOrder(const bv::ViewPoint& view);

  /// Per cell of this frame (on vtkSMPTools threads): Active (control points finite, not
  /// skipped), its screen box and its depth key (smallest view depth of the corners of the
  /// world box of its control points), from the world boxes kept in Hulls. With a table, a
  /// cell whose control values all lie where its opacity is 0 keeps an empty box (it takes
  /// part in the visibility order, but is not rendered), counted in Transparent; Unseen
  /// counts the others of an empty box (off screen or holding no pixel centre).
  void CellBoxes(
    bool trilinear, double beta, bool limit, const bv::TransferFunctionTable* transparent)
  {
    const vtkIdType ncells = this->NumberOfCells();
    this->CellHulls(trilinear, beta, limit);
    this->Key.assign(static_cast<size_t>(ncells), 0.f);
    this->Box.assign(static_cast<size_t>(ncells), CompactRect{});
    this->Active.assign(static_cast<size_t>(ncells), 0);
    std::atomic<vtkIdType> skipped{ 0 }, unseen{ 0 };
    vtkSMPTools::For(0, ncells,
      [&](vtkIdType begin, vtkIdType end)
      {
        vtkIdType n = 0, e = 0;
        for (vtkIdType c = begin; c < end; ++c)
        {
          const float* h = &this->Hulls[HullSize * static_cast<size_t>(c)];
          if (std::isnan(h[0]))
            continue;
          const double lo[3] = { h[0], h[1], h[2] }, hi[3] = { h[3], h[4], h[5] };
          double minDepth = 0.0;
          bv::PixelRect box;
          bv::CellRenderer::BoxBounds(lo, hi, this->Frame, this->Frame.Bounds(), box, minDepth);
          this->Active[c] = 1;
          this->Key[c] = static_cast<float>(minDepth);
          if (transparent && transparent->Transparent(h[6], h[7]))
            ++n;
          else if (box.Empty())
            ++e;
          else
            this->Box[c] = CompactRect(box);
        }
        skipped += n;
        unseen += e;
      });
    this->Transparent = skipped.load();
    this->Unseen = unseen.load();
  }
  vtkIdType Transparent = 0, Unseen = 0;

  /// The world box and data range of every cell's control points (x0, y0, z0, x1, y1, z1, s0,
  /// s1, rounded outwards to float; NaN where the cell is skipped or a control point is not
  /// finite), computed when the input or the control points' parameters changed: the frames
  /// then need no control points for their boxes, nor for the cells the transfer function
  /// makes transparent (32 bytes per cell).
  static constexpr size_t HullSize = 8;
  std::vector<float> Hulls;
  bool HullsValid = false;
  bool HullsTrilinear = false, HullsLimit = false;
  double HullsBeta = 0.0;
  void CellHulls(bool trilinear, double beta, bool limit)
  {
    if (this->HullsValid && this->HullsTrilinear == trilinear && this->HullsBeta == beta &&
      this->HullsLimit == limit)
      return;
    const vtkIdType ncells = this->NumberOfCells();
    this->Hulls.assign(
      HullSize * static_cast<size_t>(ncells), std::numeric_limits<float>::quiet_NaN());
    this->Hulls.shrink_to_fit();
    vtkSMPThreadLocal<std::vector<double>> scratch;
    vtkSMPTools::For(0, ncells,
      [&](vtkIdType begin, vtkIdType end)
      {
        std::vector<double>& s = scratch.Local();
        double ctrl[256];
        for (vtkIdType c = begin; c < end; ++c)
        {
          if (!this->ControlPoints(c, trilinear, beta, limit, ctrl, s))
            continue;
          double lo[4] = { VTK_DOUBLE_MAX, VTK_DOUBLE_MAX, VTK_DOUBLE_MAX, VTK_DOUBLE_MAX };
          double hi[4] = { -VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX };
          bool finite = true;
          for (int i = 0; i < 64 && finite; ++i)
          {
            const double* p = ctrl + 4 * i;
            finite = std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]) &&
              std::isfinite(p[3]);
            for (int a = 0; a < 4; ++a)
            {
              lo[a] = std::min(lo[a], p[a]);
              hi[a] = std::max(hi[a], p[a]);
            }
          }
          if (!finite)
            continue;
          float* h = &this->Hulls[HullSize * static_cast<size_t>(c)];
          const int slot[4][2] = { { 0, 3 }, { 1, 4 }, { 2, 5 }, { 6, 7 } };
          for (int a = 0; a < 4; ++a)
          {
            // Rounded outwards: the float box still holds every control point (a data value
            // beyond float's range rounds to infinity, which the table clamps).
            float l = static_cast<float>(lo[a]), u = static_cast<float>(hi[a]);
            if (static_cast<double>(l) > lo[a])
              l = std::nextafter(l, -std::numeric_limits<float>::infinity());
            if (static_cast<double>(u) < hi[a])
              u = std::nextafter(u, std::numeric_limits<float>::infinity());
            h[slot[a][0]] = l;
            h[slot[a][1]] = u;
          }
        }
      });
    this->HullsTrilinear = trilinear;
    this->HullsBeta = beta;
    this->HullsLimit = limit;
    this->HullsValid = true;
  }

  /// RenderMethod REFERENCE: the cells' rays integrated exactly, in row tiles.
  bool RenderReference(vtkBezierVolumeMapper* self, const bv::TransferFunctionTable& table,
    const bv::RenderSettings& settings, vtkRenderWindow* abortWindow);
};

//------------------------------------------------------------------------------
vtkBezierVolumeMapper::vtkBezierVolumeMapper()
  : Internals(new vtkInternals)
{
  // Null when no rendering backend registered its factory (RenderImage still works).
  this->ImageDisplayHelper = vtkRayCastImageDisplayHelper::New();
  if (this->ImageDisplayHelper)
  {
    this->ImageDisplayHelper->PreMultipliedColorsOn();
  }
  this->Timer = vtkTimerLog::New();
}

//------------------------------------------------------------------------------
vtkBezierVolumeMapper::~vtkBezierVolumeMapper()
{
  if (this->ImageDisplayHelper)
  {
    this->ImageDisplayHelper->Delete();
  }
  this->Timer->Delete();
}

//------------------------------------------------------------------------------
int vtkBezierVolumeMapper::FillInputPortInformation(int vtkNotUsed(port), vtkInformation* info)
{
  info->Remove(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE());
  info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkStructuredGrid");
  info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkUnstructuredGrid");
  info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkCompositeDataSet");
  return 1;
}

//------------------------------------------------------------------------------
double* vtkBezierVolumeMapper::GetBounds()
{
  vtkMath::UninitializeBounds(this->Bounds);
  if (this->GetNumberOfInputConnections(0) < 1)
  {
    return this->Bounds;
  }
  this->Update();
  vtkDataObject* input = this->GetInputDataObject(0, 0);
  if (auto ds = vtkDataSet::SafeDownCast(input))
  {
    ds->GetBounds(this->Bounds);
  }
  else if (auto cds = vtkCompositeDataSet::SafeDownCast(input))
  {
    cds->GetBounds(this->Bounds);
  }
  return this->Bounds;
}

//------------------------------------------------------------------------------
vtkIdType vtkBezierVolumeMapper::GetStateMemorySize()
{
  const vtkInternals& in = *this->Internals;
  auto bytes = [](const auto& v)
  {
    return static_cast<vtkIdType>(
      v.capacity() * sizeof(typename std::decay_t<decltype(v)>::value_type));
  };
  vtkIdType blocks = 0;
  for (const auto& b : in.Blocks)
    blocks += static_cast<vtkIdType>(b->MemorySize());
  // The joined faces' map: buckets, and nodes of a key, a value and a link.
  const vtkIdType joined = static_cast<vtkIdType>(
    in.Joined.bucket_count() * sizeof(void*) + in.Joined.size() * 3 * sizeof(int64_t));
  return blocks + bytes(in.Joins) + joined + bytes(in.Hulls) + bytes(in.Key) + bytes(in.Box) +
    bytes(in.Active) + bytes(in.Front) + bytes(in.Behind) + bytes(in.Order) + bytes(in.Cycle);
}

//------------------------------------------------------------------------------
void vtkBezierVolumeMapper::SetInputData(vtkDataObject* input)
{
  this->SetInputDataInternal(0, input);
}

//------------------------------------------------------------------------------
void vtkBezierVolumeMapper::ReleaseGraphicsResources(vtkWindow* win)
{
  if (this->ImageDisplayHelper)
  {
    this->ImageDisplayHelper->ReleaseGraphicsResources(win);
  }
  this->Internals->Workers.clear();
  std::vector<double>().swap(this->Internals->RowCost);
}

//------------------------------------------------------------------------------
vtkIdType vtkBezierVolumeMapper::GetScratchMemorySize()
{
  size_t bytes = 0;
  for (const auto& w : this->Internals->Workers)
    bytes += sizeof(*w) + w->Renderer.MemorySize() + w->Scratch.capacity() * sizeof(double);
  return static_cast<vtkIdType>(bytes + this->Internals->RowCost.capacity() * sizeof(double));
}

//------------------------------------------------------------------------------
bool vtkBezierVolumeBlock::Prepare(
  vtkDataSet* input, vtkDataArray* scalars, int component, const std::string& name, vtkObject* self)
{
  this->Input = input;
  this->InputTime = input->GetMTime();
  this->Scalars = scalars;
  this->ScalarsTime = scalars->GetMTime();
  this->Component = component;

  // One scalar value per point: the component or the magnitude; non-finite values stay so
  // (their nodes or cells are skipped). Kept as a copy for unstructured input only.
  const vtkIdType np = input->GetNumberOfPoints();
  const bool structured = vtkStructuredGrid::SafeDownCast(input) != nullptr;
  if (!structured)
  {
    this->PointScalars.resize(static_cast<size_t>(np));
  }
  const int ncomp = scalars->GetNumberOfComponents();
  std::vector<double> tuple(static_cast<size_t>(ncomp));
  double lo = VTK_DOUBLE_MAX, hi = -VTK_DOUBLE_MAX;
  for (vtkIdType p = 0; p < np; ++p)
  {
    double v;
    if (component >= 0)
    {
      v = scalars->GetComponent(p, component);
    }
    else
    {
      scalars->GetTuple(p, tuple.data());
      double s = 0.0;
      for (double t : tuple)
        s += t * t;
      v = std::sqrt(s);
    }
    if (!structured)
    {
      this->PointScalars[p] = v;
    }
    if (std::isfinite(v))
    {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  if (!(lo <= hi))
  {
    vtkErrorWithObjectMacro(self, << name << "The scalars "
                                  << (scalars->GetName() ? scalars->GetName() : "")
                                  << " have no finite value.");
    return false;
  }
  this->Range[0] = lo;
  this->Range[1] = hi;

  if (auto sg = vtkStructuredGrid::SafeDownCast(input))
  {
    this->Structured = true;
    if (!this->Nodes.InitializeReferences(sg, scalars, component, self))
    {
      return false;
    }
    const int* dims = this->Nodes.GetDimensions();
    for (int a = 0; a < 3; ++a)
      this->Cells[a] = dims[a] - 1;
    this->SmallestCellCount = std::min({ this->Cells[0], this->Cells[1], this->Cells[2] });
    if (this->Nodes.GetNumberOfSkippedCells() > 0)
    {
      vtkWarningWithObjectMacro(
        self, << name << this->Nodes.GetNumberOfSkippedCells()
              << " cells skipped (blanked, ghost, or with a non-finite corner).");
    }
    if (this->Nodes.GetNumberOfInvertedCells() > 0)
    {
      vtkWarningWithObjectMacro(
        self, << name << this->Nodes.GetNumberOfInvertedCells()
              << " cells are inverted or of zero volume (rendered as they are).");
    }
    return true;
  }
  auto ug = vtkUnstructuredGrid::SafeDownCast(input);
  if (!ug)
  {
    vtkErrorWithObjectMacro(
      self, << name << "Input of type " << input->GetClassName()
            << " is not supported: use a vtkStructuredGrid or a vtkUnstructuredGrid of (Bezier) "
               "hexahedra.");
    return false;
  }
  this->Structured = false;
  this->Grid = ug;
  if (!ug->GetPoints() || ug->GetNumberOfCells() == 0)
  {
    vtkErrorWithObjectMacro(self, << name << "The unstructured grid has no cells.");
    return false;
  }
  vtkDataArray* degrees = ug->GetCellData()->GetHigherOrderDegrees();
  const vtkIdType nc = ug->GetNumberOfCells();
  vtkIdType badDegrees = 0, unsupported = 0;
  for (vtkIdType c = 0; c < nc; ++c)
  {
    const int type = ug->GetCellType(c);
    const vtkIdType* pts = nullptr;
    vtkIdType npts = 0;
    ug->GetCellPoints(c, npts, pts);
    std::array<uint8_t, 3> d{ 1, 1, 1 };
    if (type == VTK_HEXAHEDRON)
    {
      if (npts != 8)
      {
        ++badDegrees;
        continue;
      }
    }
    else if (type == VTK_BEZIER_HEXAHEDRON)
    {
      int o[3];
      if (degrees && degrees->GetNumberOfComponents() >= 3)
      {
        double t[3];
        degrees->GetTuple(c, t);
        for (int a = 0; a < 3; ++a)
          o[a] = static_cast<int>(t[a]);
      }
      else
      {
        const int n = static_cast<int>(std::lround(std::cbrt(static_cast<double>(npts)))) - 1;
        o[0] = o[1] = o[2] = n;
      }
      bool ok = true;
      for (int a = 0; a < 3; ++a)
        ok = ok && o[a] >= 1 && o[a] <= 3;
      if (!ok || static_cast<vtkIdType>(o[0] + 1) * (o[1] + 1) * (o[2] + 1) != npts)
      {
        ++badDegrees;
        continue;
      }
      d = { static_cast<uint8_t>(o[0]), static_cast<uint8_t>(o[1]), static_cast<uint8_t>(o[2]) };
    }
    else
    {
      ++unsupported;
      continue;
    }
    bool finite = true;
    for (vtkIdType i = 0; i < npts && finite; ++i)
    {
      double x[3];
      ug->GetPoints()->GetPoint(pts[i], x);
      finite = std::isfinite(x[0]) && std::isfinite(x[1]) && std::isfinite(x[2]) &&
        std::isfinite(this->PointScalars[pts[i]]);
    }
    if (!finite)
    {
      ++badDegrees;
      continue;
    }
    this->CellIds.push_back(c);
    this->Degrees.push_back(d);
  }
  if (unsupported > 0)
  {
    vtkWarningWithObjectMacro(
      self, << name << unsupported
            << " cells skipped: only VTK_BEZIER_HEXAHEDRON and VTK_HEXAHEDRON cells are rendered.");
  }
  if (badDegrees > 0)
  {
    vtkWarningWithObjectMacro(
      self, << name << badDegrees
            << " hexahedra skipped: degrees outside 1..3 or not matching their point count, or "
               "non-finite points or scalars.");
  }
  if (this->CellIds.empty())
  {
    vtkErrorWithObjectMacro(
      self, << name
            << "No renderable cell (VTK_BEZIER_HEXAHEDRON or VTK_HEXAHEDRON) in the input.");
    return false;
  }
  // Face adjacency through the corner points.
  const vtkIdType n = static_cast<vtkIdType>(this->CellIds.size());
  this->Neighbours.assign(static_cast<size_t>(6 * n), -1);
  this->FaceBack.assign(static_cast<size_t>(6 * n), -1);
  std::unordered_map<FaceKey, vtkIdType, FaceKeyHash> open;
  open.reserve(static_cast<size_t>(3 * n));
  // The sorted ids of all points of face f of cell c (its corners, edges and inside).
  auto facePoints = [&](vtkIdType c, int f, std::vector<vtkIdType>& out)
  {
    const vtkIdType* cp = nullptr;
    vtkIdType count = 0;
    ug->GetCellPoints(this->CellIds[c], count, cp);
    const std::array<uint8_t, 3>& d = this->Degrees[c];
    const int order[3] = { d[0], d[1], d[2] };
    const int axis = f / 2, a = (axis + 1) % 3, b = (axis + 2) % 3;
    out.clear();
    for (int v = 0; v <= d[b]; ++v)
      for (int u = 0; u <= d[a]; ++u)
      {
        int ijk[3];
        ijk[axis] = (f & 1) ? d[axis] : 0;
        ijk[a] = u;
        ijk[b] = v;
        out.push_back(
          cp[vtkHigherOrderHexahedron::PointIndexFromIJK(ijk[0], ijk[1], ijk[2], order)]);
      }
    std::sort(out.begin(), out.end());
  };
  std::vector<vtkIdType> mine, theirs;
  for (vtkIdType c = 0; c < n; ++c)
  {
    const vtkIdType* pts = nullptr;
    vtkIdType npts = 0;
    ug->GetCellPoints(this->CellIds[c], npts, pts);
    for (int f = 0; f < 6; ++f)
    {
      FaceKey key;
      for (int v = 0; v < 4; ++v)
        key.Ids[v] = pts[HexFaces[f][v]];
      std::sort(key.Ids.begin(), key.Ids.end());
      auto it = open.find(key);
      if (it == open.end())
      {
        open.emplace(key, 6 * c + f);
      }
      else
      {
        const vtkIdType other = it->second;
        this->Neighbours[6 * c + f] = other / 6;
        this->Neighbours[other] = c;
        open.erase(it);
        facePoints(c, f, mine);
        facePoints(other / 6, static_cast<int>(other % 6), theirs);
        if (mine == theirs)
        {
          this->FaceBack[6 * c + f] = static_cast<int8_t>(other % 6);
          this->FaceBack[other] = static_cast<int8_t>(f);
        }
      }
    }
  }
  this->SmallestCellCount =
    std::max(1, static_cast<int>(std::lround(std::cbrt(static_cast<double>(n)))));
  return true;
}

//------------------------------------------------------------------------------
void vtkBezierVolumeMapper::vtkInternals::JoinFaces()
{
  this->Joins.clear();
  this->Joined.clear();
  struct OpenFace
  {
    std::array<double, 12> Key; // the four corners, sorted lexicographically
    int64_t Face;               // 6 c + f
  };
  std::vector<OpenFace> open;
  auto add = [&](const vtkBezierVolumeBlock& b, vtkIdType local, int f)
  {
    glm::dvec3 corner[8];
    b.Corners(local, corner);
    std::array<glm::dvec3, 4> p;
    for (int v = 0; v < 4; ++v)
    {
      p[v] = corner[HexFaces[f][v]];
      if (!std::isfinite(p[v].x) || !std::isfinite(p[v].y) || !std::isfinite(p[v].z))
        return;
    }
    std::sort(p.begin(), p.end(),
      [](const glm::dvec3& a, const glm::dvec3& c)
      { return a.x < c.x || (a.x == c.x && (a.y < c.y || (a.y == c.y && a.z < c.z))); });
    for (int v = 0; v < 3; ++v)
      if (p[v] == p[v + 1])
        return; // a collapsed face (an axis or a pole) matches too many others to decide
    OpenFace o;
    for (int v = 0; v < 4; ++v)
      for (int a = 0; a < 3; ++a)
        o.Key[3 * v + a] = p[v][a];
    o.Face = 6 * (b.Offset + local) + f;
    open.push_back(o);
  };
  for (const auto& block : this->Blocks)
  {
    const vtkBezierVolumeBlock& b = *block;
    if (b.Structured)
    {
      const int* n = b.Cells;
      for (int f = 0; f < 6; ++f)
      {
        const int axis = f / 2, u = (axis + 1) % 3, w = (axis + 2) % 3;
        int idx[3];
        idx[axis] = (f % 2) ? n[axis] - 1 : 0;
        for (idx[w] = 0; idx[w] < n[w]; ++idx[w])
          for (idx[u] = 0; idx[u] < n[u]; ++idx[u])
            add(b,
              idx[0] +
                static_cast<vtkIdType>(n[0]) * (idx[1] + static_cast<vtkIdType>(n[1]) * idx[2]),
              f);
      }
    }
    else
    {
      for (vtkIdType c = 0; c < b.NumberOfCells(); ++c)
        for (int f = 0; f < 6; ++f)
          if (b.Neighbours[6 * c + f] < 0)
            add(b, c, f);
    }
  }
  std::sort(open.begin(), open.end(),
    [](const OpenFace& a, const OpenFace& b)
    { return a.Key < b.Key || (a.Key == b.Key && a.Face < b.Face); });
  for (size_t i = 0; i < open.size();)
  {
    size_t j = i + 1;
    while (j < open.size() && open[j].Key == open[i].Key)
      ++j;
    // Exactly two faces, of two cells: a shared face. More are ambiguous and stay apart.
    if (j == i + 2 && open[i].Face / 6 != open[i + 1].Face / 6)
    {
      this->Joins.push_back({ open[i].Face, open[i + 1].Face });
      this->Joined[open[i].Face] = open[i + 1].Face / 6;
      this->Joined[open[i + 1].Face] = open[i].Face / 6;
    }
    i = j;
  }
}

//------------------------------------------------------------------------------
void vtkBezierVolumeMapper::vtkInternals::FaceOrder(const bv::ViewPoint& view)
{
  const vtkIdType ncells = this->NumberOfCells();
  this->Front.assign(static_cast<size_t>(ncells), 0);
  this->Behind.assign(static_cast<size_t>(ncells), 0);
  // The face f of cell c (corners, centre) that it shares with m's face back.
  auto decide =
    [&](int64_t c, int f, int64_t m, int back, const glm::dvec3* corner, const glm::dvec3& centre)
  {
    const glm::dvec3 p00 = corner[HexFaces[f][0]], p10 = corner[HexFaces[f][1]],
                     p11 = corner[HexFaces[f][2]], p01 = corner[HexFaces[f][3]];
    const glm::dvec3 along = 0.25 * (p00 + p10 + p11 + p01) - centre;
    const double side = view.FaceSide(p00, p10, p11, p01, along);
    if (side == 0.0 || !std::isfinite(side))
      return;
    if (side > 0.0) // the viewer is outside c through f: m is in front of c
    {
      this->Front[c] |= static_cast<uint8_t>(1u << f);
      this->Behind[m] |= static_cast<uint8_t>(1u << back);
    }
    else
    {
      this->Behind[c] |= static_cast<uint8_t>(1u << f);
      this->Front[m] |= static_cast<uint8_t>(1u << back);
    }
  };
  auto centreOf = [](const glm::dvec3* corner)
  {
    glm::dvec3 centre(0.0);
    for (int v = 0; v < 8; ++v)
      centre += corner[v] / 8.0;
    return centre;
  };
  for (const auto& block : this->Blocks)
  {
    const vtkBezierVolumeBlock& b = *block;
    if (b.Structured)
    {
      // On vtkSMPTools threads: per axis the even planes, then the odd ones (a plane's faces
      // touch the cells on its two sides only, so planes two apart write disjoint masks); the
      // masks are the serial StructuredFaceOrder's (or-ed bits).
      const int* dims = b.Nodes.GetDimensions();
      auto point = [&b](int i, int j, int k) { return b.NodePoint(i, j, k); };
      uint8_t* front = this->Front.data() + b.Offset;
      uint8_t* behind = this->Behind.data() + b.Offset;
      for (int axis = 0; axis < 3; ++axis)
        for (int parity = 0; parity < 2; ++parity)
          vtkSMPTools::For(0, bv::StructuredFacePlanes(dims, axis, parity),
            [&](vtkIdType i0, vtkIdType i1)
            {
              for (vtkIdType i = i0; i < i1; ++i)
                bv::StructuredFacePlane(dims, point, view, front, behind, axis,
                  bv::StructuredFacePlaneAt(parity, static_cast<int>(i)));
            });
      continue;
    }
    for (vtkIdType c = 0; c < b.NumberOfCells(); ++c)
    {
      glm::dvec3 corner[8];
      b.Corners(c, corner);
      const glm::dvec3 centre = centreOf(corner);
      for (int f = 0; f < 6; ++f)
      {
        const vtkIdType m = b.Neighbours[6 * c + f];
        if (m < c) // decided once per face, by the lower cell (and -1: boundary)
          continue;
        int back = 0;
        while (back < 6 && b.Neighbours[6 * m + back] != c)
          ++back;
        if (back < 6)
          decide(b.Offset + c, f, b.Offset + m, back, corner, centre);
      }
    }
  }
  for (const auto& join : this->Joins)
  {
    const int64_t c = join[0] / 6, m = join[1] / 6;
    const vtkBezierVolumeBlock& b = this->BlockOf(c);
    glm::dvec3 corner[8];
    b.Corners(c - b.Offset, corner);
    decide(
      c, static_cast<int>(join[0] % 6), m, static_cast<int>(join[1] % 6), corner, centreOf(corner));
  }
}

//------------------------------------------------------------------------------
bool vtkBezierVolumeMapper::PrepareInput()
{
  vtkInternals& in = *this->Internals;
  vtkDataObject* input =
    this->GetNumberOfInputConnections(0) > 0 ? this->GetInputDataObject(0, 0) : nullptr;
  if (!input)
  {
    vtkErrorMacro("No input.");
    in.Valid = false;
    return false;
  }

  // The datasets to render: the input, or the leaves of a composite input that have cells.
  struct Source
  {
    vtkDataSet* Data;
    vtkMTimeType DataTime;
    vtkDataArray* Scalars;
    vtkMTimeType ScalarsTime;
    int Component;
    std::string Name;
  };
  std::vector<Source> sources;
  auto composite = vtkCompositeDataSet::SafeDownCast(input);
  vtkIdType unsupportedBlocks = 0;
  if (composite)
  {
    vtkSmartPointer<vtkCompositeDataIterator> it;
    it.TakeReference(composite->NewIterator());
    for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
    {
      auto ds = vtkDataSet::SafeDownCast(it->GetCurrentDataObject());
      if (ds && ds->GetNumberOfCells() == 0)
        continue; // an empty piece: nothing to say
      if (!vtkStructuredGrid::SafeDownCast(ds) && !vtkUnstructuredGrid::SafeDownCast(ds))
      {
        ++unsupportedBlocks;
        continue;
      }
      sources.push_back(Source{ ds, ds->GetMTime(), nullptr, 0, 0,
        "Block " + std::to_string(it->GetCurrentFlatIndex()) + ": " });
    }
  }
  else if (auto ds = vtkDataSet::SafeDownCast(input))
  {
    sources.push_back(Source{ ds, ds->GetMTime(), nullptr, 0, 0, std::string() });
  }
  else
  {
    vtkErrorMacro("Input of type " << input->GetClassName()
                                   << " is not supported: use a vtkStructuredGrid, a "
                                      "vtkUnstructuredGrid of (Bezier) hexahedra, or a composite "
                                      "dataset of them.");
    in.Valid = false;
    return false;
  }

  // Their scalars.
  vtkInformation* selected = this->GetInputArrayInformation(0);
  const bool byName = selected && selected->Has(vtkDataObject::FIELD_NAME());
  std::vector<std::string> missing;
  for (Source& s : sources)
  {
    int cellFlag = 0;
    vtkDataArray* scalars = nullptr;
    if (byName)
    {
      // SetInputArrayToProcess(0, ...) takes precedence over ScalarMode / SelectScalarArray.
      int association = vtkDataObject::FIELD_ASSOCIATION_POINTS;
      scalars = this->GetInputArrayToProcess(0, s.Data, association);
      cellFlag = association == vtkDataObject::FIELD_ASSOCIATION_CELLS ? 1 : 0;
    }
    else
    {
      scalars = vtkAbstractMapper::GetScalars(
        s.Data, this->ScalarMode, this->ArrayAccessMode, this->ArrayId, this->ArrayName, cellFlag);
    }
    std::string problem;
    if (!scalars)
    {
      problem = "No scalars to render: the input has no point scalars" +
        (this->ArrayName && *this->ArrayName ? std::string(" named ") + this->ArrayName
                                             : std::string()) +
        ".";
    }
    else if (cellFlag)
    {
      problem = std::string("Cell scalars are not supported: select a point data array (") +
        (scalars->GetName() ? scalars->GetName() : "unnamed") + " is cell data).";
    }
    if (!problem.empty())
    {
      if (!composite)
      {
        vtkErrorMacro(<< problem);
        in.Valid = false;
        return false;
      }
      missing.push_back(s.Name + problem);
      continue;
    }
    const int ncomp = scalars->GetNumberOfComponents();
    s.Scalars = scalars;
    s.ScalarsTime = scalars->GetMTime();
    s.Component = ncomp == 1
      ? 0
      : (this->VectorMode == MAGNITUDE ? -1 : std::min(this->VectorComponent, ncomp - 1));
  }

  // Kept while nothing it was built from changed.
  if (in.Valid && in.Input == input && in.InputTime == input->GetMTime())
  {
    size_t b = 0;
    bool same = true;
    for (const Source& s : sources)
    {
      if (!s.Scalars)
        continue;
      const vtkBezierVolumeBlock* block = b < in.Blocks.size() ? in.Blocks[b].get() : nullptr;
      if (!block || block->Input != s.Data || block->InputTime != s.DataTime ||
        block->Scalars != s.Scalars || block->ScalarsTime != s.ScalarsTime ||
        block->Component != s.Component)
      {
        same = false;
        break;
      }
      ++b;
    }
    if (same && b == in.Blocks.size())
    {
      return true;
    }
  }
  in.Valid = false;
  in.HullsValid = false;
  in.Input = input;
  in.InputTime = input->GetMTime();
  in.Blocks.clear();
  in.Joins.clear();
  in.Joined.clear();
  this->NumberOfJoinedFaces = 0;

  if (unsupportedBlocks > 0)
  {
    vtkWarningMacro(<< unsupportedBlocks << (unsupportedBlocks == 1 ? " block" : " blocks")
                    << " skipped: only vtkStructuredGrid and vtkUnstructuredGrid blocks are "
                       "rendered.");
  }
  for (const std::string& m : missing)
  {
    vtkWarningMacro(<< m << " The block is skipped.");
  }
  double lo = VTK_DOUBLE_MAX, hi = -VTK_DOUBLE_MAX;
  int smallest = VTK_INT_MAX;
  vtkBoundingBox bounds;
  vtkIdType offset = 0;
  size_t tried = 0;
  for (const Source& s : sources)
  {
    if (!s.Scalars)
      continue;
    ++tried;
    auto block = std::make_unique<vtkBezierVolumeBlock>();
    block->Offset = offset;
    if (!block->Prepare(s.Data, s.Scalars, s.Component, s.Name, this))
    {
      if (!composite)
        return false;
      continue; // the block said why
    }
    offset += block->NumberOfCells();
    lo = std::min(lo, block->Range[0]);
    hi = std::max(hi, block->Range[1]);
    smallest = std::min(smallest, block->SmallestCellCount);
    bounds.AddBounds(s.Data->GetBounds());
    in.Blocks.push_back(std::move(block));
  }
  if (in.Blocks.empty())
  {
    vtkErrorMacro("Nothing to render: the composite input has "
      << (tried == 0 ? "no vtkStructuredGrid or vtkUnstructuredGrid block with cells and point "
                       "scalars"
                     : "no block that can be rendered")
      << ".");
    return false;
  }
  in.Range[0] = lo;
  in.Range[1] = hi;
  in.SmallestCellCount = std::max(1, smallest);
  bounds.GetBounds(in.Bounds);
  in.JoinFaces();
  this->NumberOfJoinedFaces = static_cast<vtkIdType>(in.Joins.size());
  in.Valid = true;
  return true;
}

//------------------------------------------------------------------------------
bool vtkBezierVolumeMapper::RenderFrame(vtkVolumeProperty* property, vtkRenderWindow* abortWindow)
{
  vtkInternals& in = *this->Internals;
  bv::Frame& frame = in.Frame;
  const double t0 = vtkTimerLog::GetUniversalTime();
  this->NumberOfCellsRendered = this->NumberOfCellsCulled = this->NumberOfCellsSkipped = 0;
  this->NumberOfCellsTransparent = 0;
  this->NumberOfSamples = this->NumberOfSegmentsComposited = this->NumberOfRedundantSamples = 0;
  this->NumberOfCellsInCycles = 0;
  this->SetupTime = this->SortTime = this->CompositeTime = 0.0;
  this->SetAbortExecute(0); // as executives do before each execution
  this->UpdateProgress(0.0);
  if (!property)
  {
    vtkErrorMacro("No volume property.");
    return false;
  }
  if (!this->PrepareInput())
  {
    return false;
  }

  // Transfer function table over the transfer functions' own range (values beyond it clamp to
  // its ends, as VTK's transfer functions do), so the same property renders a grid and its
  // Bezier cells alike; the data range where the functions have no extent.
  double lo = VTK_DOUBLE_MAX, hi = -VTK_DOUBLE_MAX;
  auto extend = [&](const double* r)
  {
    if (r && std::isfinite(r[0]) && std::isfinite(r[1]))
    {
      lo = std::min(lo, r[0]);
      hi = std::max(hi, r[1]);
    }
  };
  if (property->GetColorChannels(0) == 3 && property->GetRGBTransferFunction(0))
  {
    extend(property->GetRGBTransferFunction(0)->GetRange());
  }
  else if (property->GetGrayTransferFunction(0))
  {
    extend(property->GetGrayTransferFunction(0)->GetRange());
  }
  if (property->GetScalarOpacity(0))
  {
    extend(property->GetScalarOpacity(0)->GetRange());
  }
  if (!(hi > lo))
  {
    lo = in.Range[0];
    hi = in.Range[1] > in.Range[0] ? in.Range[1] : in.Range[0] + 1.0;
  }
  bv::TransferFunctionTable table;
  {
    const int n = 1024;
    std::vector<float> rgb(3 * n), alpha(n);
    if (property->GetColorChannels(0) == 3 && property->GetRGBTransferFunction(0))
    {
      property->GetRGBTransferFunction(0)->GetTable(lo, hi, n, rgb.data());
    }
    else if (property->GetGrayTransferFunction(0))
    {
      std::vector<float> gray(n);
      property->GetGrayTransferFunction(0)->GetTable(lo, hi, n, gray.data());
      for (int i = 0; i < n; ++i)
        rgb[3 * i] = rgb[3 * i + 1] = rgb[3 * i + 2] = gray[i];
    }
    else
    {
      std::fill(rgb.begin(), rgb.end(), 1.f);
    }
    if (property->GetScalarOpacity(0))
    {
      property->GetScalarOpacity(0)->GetTable(lo, hi, n, alpha.data());
    }
    int i = 0;
    table.Build(n, lo, hi,
      [&](double, float c[4])
      {
        c[0] = rgb[3 * i];
        c[1] = rgb[3 * i + 1];
        c[2] = rgb[3 * i + 2];
        c[3] = alpha[i];
        ++i;
      });
  }
  bv::RenderSettings settings;
  settings.Opacity = this->OpacityMode == PHYSICAL
    ? bv::OpacityMode::Physical
    : (this->OpacityMode == PER_LAYER ? bv::OpacityMode::PerLayer : bv::OpacityMode::None);
  settings.UnitDistance = std::max(property->GetScalarOpacityUnitDistance(0), 1e-12);
  settings.StepScale = this->StepScale;
  settings.MaxSteps = this->MaximumStepsPerAxis;
  settings.Thickness =
    this->UseThicknessCorrection ? bv::NonLinearThickness(this->Gamma, in.SmallestCellCount) : 1.0;

  if (this->RenderMethod == REFERENCE)
  {
    return in.RenderReference(this, table, settings, abortWindow);
  }
  const bool trilinear = this->InterpolationMode == TRILINEAR; // structured blocks only
  const double beta = this->Tension;
  const bool limit = this->UseMonotoneLimiter != 0;
  const vtkIdType ncells = in.NumberOfCells();
  bool aborted = false; // set on this thread, while the workers composite
  long long overflows = 0;

  vtkBezierVolumeThreads::Run(this->NumberOfThreads,
    [&]()
    {
      // Per cell: active, depth key, screen box (empty where the cell is transparent).
      in.CellBoxes(trilinear, beta, limit, this->SkipTransparentCells ? &table : nullptr);
      this->NumberOfCellsTransparent = in.Transparent;
      vtkIdType inactive = 0;
      for (uint8_t a : in.Active)
        inactive += a ? 0 : 1;
      this->NumberOfCellsSkipped = inactive;
      this->SetupTime = Milliseconds(t0);
      this->UpdateProgress(0.1);

      // Visibility order: min z here; the topological order's face masks and keys here, the
      // order itself below, made on this thread while the workers composite it (a band waits
      // for the batch it takes to be published).
      const double t1 = vtkTimerLog::GetUniversalTime();
      const bool streamed = this->SortMode != SORT_MIN_Z;
      if (this->SortMode == SORT_MIN_Z)
      {
        in.Order = bv::MinZOrder(in.Key);
        in.Order.erase(std::remove_if(in.Order.begin(), in.Order.end(),
                         [&](int64_t c) { return !in.Active[c]; }),
          in.Order.end());
        in.Cycle.assign(in.Order.size(), bv::NotInCycle);
      }
      else
      {
        const glm::dmat4 inv = glm::inverse(frame.WorldToView);
        bv::ViewPoint view;
        view.Parallel = frame.Parallel;
        view.Eye = glm::dvec3(inv * glm::dvec4(0, 0, 0, 1));
        view.TowardViewer = glm::normalize(glm::dvec3(inv * glm::dvec4(0, 0, 1, 0)));
        in.FaceOrder(view);
        // Ready cells by depth in steps, within a step brick by brick of the grid, within a
        // brick in grid order (bv::QuantizeKeys, bv::TileKeys).
        bv::QuantizeKeys(in.Key, in.Active, DepthKeySteps);
        std::vector<bv::CellBlock> blocks;
        for (const auto& b : in.Blocks)
        {
          bv::CellBlock cb;
          cb.First = b->Offset;
          cb.Count = b->NumberOfCells();
          if (b->Structured)
            std::copy(b->Cells, b->Cells + 3, cb.Cells);
          blocks.push_back(cb);
        }
        bv::TileKeys(in.Key, in.Active, DepthKeySteps, blocks, DepthKeyTile);
      }
      // Cells to composite: the active ones (the order's length, known before it is made).
      const size_t count = static_cast<size_t>(ncells - inactive);
      if (!streamed)
      {
        this->SortTime = Milliseconds(t1);
        this->UpdateProgress(0.2);
      }
      // The first `published` cells of in.Order and in.Cycle are final (bv::TopologicalOrder's
      // publish releases them; a band acquires them before it reads them).
      std::atomic<size_t> published{ streamed ? 0 : count };
      std::mutex orderLock;
      std::condition_variable ordered; // the bands waiting for cells: more published, or stop
      auto publish = [&](int64_t k)
      {
        published.store(static_cast<size_t>(k), std::memory_order_release);
        std::lock_guard<std::mutex> guard(orderLock);
        ordered.notify_all();
      };
      auto sortCells = [&]()
      {
        auto topological = [&](auto&& neighbour)
        {
          this->NumberOfCellsInCycles = bv::TopologicalOrder(
            ncells, in.Key, in.Front, in.Behind, in.Active, neighbour, in.Order, in.Cycle, publish);
        };
        // The order asks for the neighbour across faces it has a front or behind bit for only:
        // in a single structured block with nothing joined those are its interior faces, whose
        // neighbours are the cell's index plus a stride (no division for the cell's i, j, k:
        // the serial order took 10% less on the 128^3 grid).
        if (in.Blocks.size() == 1 && in.Blocks[0]->Structured && in.Joined.empty())
        {
          const int64_t ni = in.Blocks[0]->Cells[0],
                        nij = ni * static_cast<int64_t>(in.Blocks[0]->Cells[1]);
          const int64_t across[6] = { -1, 1, -ni, ni, -nij, nij };
          topological([&across](int64_t c, int f) { return c + across[f]; });
        }
        else
          topological([&](int64_t c, int f) { return in.Neighbour(c, f); });
        this->SortTime = Milliseconds(t1);
        this->UpdateProgress(0.2);
      };

      // Compositing: screen bands, one per thread (split by the cells' row coverage), each
      // visiting the cells in visibility order, so every pixel is composited in order by one
      // thread and the image does not depend on the threads. A thread that runs out of work
      // takes the lower half of the rows of a band still running, from the cell that band has
      // reached on: the band hands them over between two batches of cells (never inside a
      // visibility cycle), so those rows have had the cells before that from it, and the rest
      // from the thread that took them. A cell across a cut is rendered in both bands.
      const int threads = std::max(1, vtkSMPTools::GetEstimatedNumberOfThreads());
      const int H = frame.Height;
      const int initial = std::max(1, std::min(threads, H / 8));
      std::vector<int> cuts{ 0 };
      // The rows' cost: the last frame's where there is one (a steady camera turns a little
      // from frame to frame), else the cells' box widths.
      if (in.RowCost.size() != static_cast<size_t>(H))
        in.RowCost.clear();
      std::vector<double> rows;
      if (initial > 1 && in.RowCost.empty())
      {
        rows.assign(static_cast<size_t>(H) + 1, 0.0);
        for (vtkIdType c = 0; c < ncells; ++c)
        {
          if (!in.Active[c])
            continue;
          const bv::PixelRect b = in.Box[c].Rect();
          if (b.Empty())
            continue;
          const double w = b.X1 - b.X0;
          rows[b.Y0] += w;
          rows[b.Y1] -= w;
        }
        double run = 0.0;
        for (int y = 0; y < H; ++y)
        {
          run += rows[y];
          rows[y] = run;
        }
        rows.resize(static_cast<size_t>(H));
      }
      else if (initial > 1)
        rows = in.RowCost;
      if (initial > 1)
      {
        double total = 0.0;
        for (int y = 0; y < H; ++y)
          total += rows[y];
        double acc = 0.0;
        for (int y = 0; y < H && static_cast<int>(cuts.size()) < initial; ++y)
        {
          acc += rows[y];
          if (acc >= total * cuts.size() / initial && y + 1 > cuts.back())
            cuts.push_back(y + 1);
        }
      }
      cuts.push_back(H);
      // A band: its rows and the first cell not yet taken, guarded by the claim lock.
      struct Band
      {
        int Y0, Y1;
        size_t Next;
        bool Started = false, Running = false;
        bv::RenderStatistics Stats;
      };
      std::vector<std::unique_ptr<Band>> bands;
      for (size_t i = 0; i + 1 < cuts.size(); ++i)
        bands.push_back(std::unique_ptr<Band>(new Band{ cuts[i], cuts[i + 1], 0 }));
      // Per cell: 1 visited by a band, 2 rendered in one (not culled by all its bands), for
      // the statistics (the bands' own counts depend on where they were cut).
      std::unique_ptr<std::atomic<uint8_t>[]> seen(
        new std::atomic<uint8_t>[static_cast<size_t>(ncells)]());
      std::mutex claimLock;
      std::condition_variable spare; // idle threads: a band to take, or nothing left to split
      int idle = 0;
      constexpr size_t Batch = 64; // cells taken at once
      constexpr int MinRows = 8;   // rows of a band at least, after a split
      auto splittable = [&](const Band& b)
      { return b.Running && b.Y1 - b.Y0 >= 2 * MinRows && count - b.Next >= 2 * Batch; };
      std::atomic<bool> stop{ false };
      // A band for a thread: one not started, else one handed over by a running band (null
      // when no band can be split any more).
      auto take = [&]() -> Band*
      {
        std::unique_lock<std::mutex> guard(claimLock);
        for (;;)
        {
          for (auto& b : bands)
            if (!b->Started)
            {
              b->Started = b->Running = true;
              return b.get();
            }
          bool any = false;
          for (auto& b : bands)
            any = any || splittable(*b);
          if (!any || stop.load())
            return nullptr;
          ++idle;
          spare.wait(guard);
          --idle;
        }
      };
      // The next batch [first, last) of band b and its rows; a thread waits idle: the lower
      // half of b's rows becomes a band of its own from here on.
      auto claim = [&](Band& b, size_t& first, size_t& last) -> bv::PixelRect
      {
        // The order is made on the main thread meanwhile: the batch published first (b.Next is
        // written by this thread only). Until all is, the published cells are outside cycles
        // (a cycle's cells come in the last publication), so no batch reaches past them.
        const size_t need = std::min(count, b.Next + Batch);
        if (published.load(std::memory_order_acquire) < need)
        {
          std::unique_lock<std::mutex> guard(orderLock);
          ordered.wait(guard,
            [&] { return published.load(std::memory_order_acquire) >= need || stop.load(); });
        }
        std::lock_guard<std::mutex> guard(claimLock);
        if (published.load(std::memory_order_acquire) < need)
        {
          first = last = b.Next; // stopped
          return bv::PixelRect{ 0, b.Y0, frame.Width, b.Y1 };
        }
        if (idle > 0 && splittable(b))
        {
          // At half of the band's rows' cost (MinRows at least on either side).
          int mid = (b.Y0 + b.Y1) / 2;
          if (!rows.empty())
          {
            double half = 0.0;
            for (int y = b.Y0; y < b.Y1; ++y)
              half += rows[y];
            half *= 0.5;
            double acc = 0.0;
            int y = b.Y0;
            while (y < b.Y1 - MinRows && acc + rows[y] <= half)
              acc += rows[y++];
            mid = std::max(y, b.Y0 + MinRows);
          }
          bands.push_back(std::unique_ptr<Band>(new Band{ mid, b.Y1, b.Next }));
          b.Y1 = mid;
        }
        first = b.Next;
        last = std::min(count, first + Batch);
        while (last < count && in.Cycle[last - 1] == bv::InCycle)
          ++last; // a cycle's segments are composited at its end: within one batch
        b.Next = last;
        if (first >= last)
          b.Running = false;
        if (idle > 0)
          spare.notify_all();
        return bv::PixelRect{ 0, b.Y0, frame.Width, b.Y1 };
      };
      // Progress in Steps steps of the rows' cells (a batch of n cells in a band of r rows
      // advances it by n r); the workers run at most two steps ahead of the step this thread
      // has reported (so an abort takes effect within them).
      constexpr size_t Steps = 20;
      const size_t all = std::max<size_t>(count * static_cast<size_t>(H), 1);
      std::atomic<size_t> visited{ 0 }, allowed{ 2 * all / Steps };
      std::mutex lock;
      std::condition_variable wake; // this thread: a step done, or a worker finished
      std::condition_variable gate; // the workers: allowed raised, or stop
      int running = 0;
      std::exception_ptr failure;
      std::vector<double> rowCost; // the threads' cost differences, summed
      auto advance = [&](size_t n)
      {
        const size_t v = visited.fetch_add(n) + n;
        if (v * Steps / all != (v - n) * Steps / all)
        {
          std::lock_guard<std::mutex> guard(lock);
          wake.notify_one();
        }
        if (v > allowed.load() && !stop.load())
        {
          std::unique_lock<std::mutex> guard(lock);
          gate.wait(guard, [&] { return v <= allowed.load() || stop.load(); });
        }
      };
      auto halt = [&]()
      {
        {
          std::lock_guard<std::mutex> guard(lock);
          stop = true;
          gate.notify_all();
        }
        {
          std::lock_guard<std::mutex> guard(orderLock);
          ordered.notify_all();
        }
        std::lock_guard<std::mutex> guard(claimLock);
        spare.notify_all();
      };
      auto work = [&](int thread)
      {
        try
        {
          double ctrl[256];
          // This thread's renderer and its stores of faces, taken by its bands in turn.
          vtkInternals::Worker& worker = *in.Workers[static_cast<size_t>(thread)];
          bv::CellRenderer& renderer = worker.Renderer;
          // The grids' nodes may have changed since the frame before.
          bv::ControlPointCache& cache = worker.ControlCache;
          cache.Reset();
          int64_t faceIds[6];
          // This thread's batch times over their bands' rows (differences, for RowCost).
          std::vector<double> cost(rows.empty() ? 0 : static_cast<size_t>(H) + 1, 0.0);
          std::vector<std::array<int, 2>> spans; // the rows of a batch's rendered cells
          for (Band* b = take(); b; b = take())
          {
            renderer.Shared.Reset();
            renderer.SharedById.Reset();
            // Counted on this thread's stack: adjacent bands' counters share cache lines.
            bv::RenderStatistics st = b->Stats;
            for (;;)
            {
              size_t first = 0, last = 0;
              const bv::PixelRect band = claim(*b, first, last);
              if (first >= last || stop.load(std::memory_order_relaxed))
                break;
              const auto started = std::chrono::steady_clock::now();
              spans.clear();
              for (size_t o = first; o < last; ++o)
              {
                const int64_t c = in.Order[o];
                // The cells of a visibility cycle: their segments sorted per pixel at its end.
                if (in.Cycle[o] != bv::NotInCycle && !renderer.IsDeferred())
                  renderer.BeginDeferred();
                const bv::PixelRect r = in.Box[c].Rect().Intersect(band);
                if (!r.Empty() &&
                  in.ControlPoints(c, trilinear, beta, limit, ctrl, worker.Scratch, &cache))
                {
                  const long long cells = st.Cells;
                  in.FaceIds(c, faceIds);
                  renderer.RenderCell(ctrl, table, settings, frame, band, st, faceIds);
                  seen[c].fetch_or(st.Cells > cells ? 3 : 1, std::memory_order_relaxed);
                  if (!cost.empty())
                    spans.push_back({ r.Y0, r.Y1 });
                }
                if (in.Cycle[o] == bv::EndOfCycle)
                  renderer.FlushDeferred(frame);
              }
              if (!cost.empty() && !spans.empty())
              {
                // The batch's time in equal shares to its rendered cells, each over its rows
                // here (one clock read a batch: one a cell cost 1-5% of the 128^3 frame).
                const double share =
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - started)
                    .count() /
                  static_cast<double>(spans.size());
                for (const auto& y : spans)
                {
                  const double perRow = share / (y[1] - y[0]);
                  cost[y[0]] += perRow;
                  cost[y[1]] -= perRow;
                }
              }
              advance((last - first) * static_cast<size_t>(band.Y1 - band.Y0));
            }
            b->Stats = st;
          }
          if (!cost.empty())
          {
            std::lock_guard<std::mutex> guard(lock);
            rowCost.resize(cost.size(), 0.0);
            for (size_t y = 0; y < cost.size(); ++y)
              rowCost[y] += cost[y];
          }
        }
        catch (...)
        {
          {
            std::lock_guard<std::mutex> guard(lock);
            if (!failure)
              failure = std::current_exception();
          }
          halt();
        }
        std::lock_guard<std::mutex> guard(lock);
        --running;
        wake.notify_one();
      };
      const int workers = threads;
      double t2 = 0.0; // the compositing's start: its first worker's
      std::vector<std::thread> pool;
      pool.reserve(static_cast<size_t>(workers));
      // A joinable std::thread must not be destroyed: should this thread throw (a thread that
      // cannot be started, a progress observer), the workers are stopped and joined first.
      auto stopAndJoin = [&]()
      {
        halt();
        for (std::thread& t : pool)
          if (t.joinable())
            t.join();
      };
      try
      {
        running = workers;
        while (in.Workers.size() < static_cast<size_t>(workers))
          in.Workers.push_back(std::unique_ptr<vtkInternals::Worker>(new vtkInternals::Worker));
        ++in.Frames;
        for (int t = 0; t < workers; ++t)
          in.Workers[static_cast<size_t>(t)]->LastFrame = in.Frames;
        // With two threads or more, all but one composite while this thread makes the order
        // (then the last starts): the threads asked for, no more, and the serial order (about
        // 3% of the 128^3 frame on two) is mostly hidden behind the compositing. A worker that
        // gets two progress steps ahead waits for this thread's progress loop (after the order).
        const int early = streamed ? workers - 1 : workers;
        t2 = vtkTimerLog::GetUniversalTime();
        for (int t = 0; t < early; ++t)
          pool.emplace_back(work, t);
        if (streamed)
        {
          sortCells();
          if (early == 0)
            t2 = vtkTimerLog::GetUniversalTime();
        }
        for (int t = early; t < workers; ++t)
          pool.emplace_back(work, t);
        for (size_t reported = 0;;)
        {
          bool done = false;
          size_t step = 0;
          {
            std::unique_lock<std::mutex> guard(lock);
            // The timeout only bounds a wait: every step and every worker's end notifies.
            wake.wait_for(guard, std::chrono::milliseconds(100),
              [&] { return running == 0 || visited.load() * Steps / all > reported; });
            done = running == 0;
            step = std::min(visited.load() * Steps / all, Steps);
          }
          if (done)
            break;
          if (step > reported)
          {
            reported = step;
            this->UpdateProgress(0.2 + 0.8 * static_cast<double>(step) / Steps);
            if (!stop &&
              ((abortWindow && abortWindow->CheckAbortStatus()) || this->GetAbortExecute()))
            {
              aborted = true;
              halt();
            }
            std::lock_guard<std::mutex> guard(lock);
            allowed = (step + 2) * all / Steps;
            gate.notify_all();
          }
        }
      }
      catch (...)
      {
        stopAndJoin();
        throw;
      }
      for (std::thread& t : pool)
        t.join();
      if (failure)
      {
        in.Workers.clear(); // a renderer may have stopped inside a visibility cycle
        std::rethrow_exception(failure);
      }
      // Kept for the next frames: a renderer per thread, up to the most threads the last
      // IdleFrames + 1 frames have used (a frame on fewer threads does not free the others'
      // memory, to be touched anew by the next frame on more; after IdleFrames such frames in
      // a row it does), each one's per-pixel state only up to MaxWorkerPixelBytes (a cell box
      // as large as the image frees it). The rows' cost is replaced where this frame measured
      // it (two threads or more, not aborted).
      while (
        !in.Workers.empty() && in.Workers.back()->LastFrame + vtkInternals::IdleFrames < in.Frames)
        in.Workers.pop_back();
      for (const auto& w : in.Workers)
        w->Renderer.Trim(vtkInternals::MaxWorkerPixelBytes);
      if (!stop && rowCost.size() == static_cast<size_t>(H) + 1)
      {
        in.RowCost.resize(static_cast<size_t>(H));
        double run = 0.0;
        for (int y = 0; y < H; ++y)
          in.RowCost[y] = std::max(run += rowCost[y], 0.0);
      }
      this->UpdateProgress(1.0);
      bv::RenderStatistics total;
      for (const auto& b : bands)
        total.Add(b->Stats);
      total.Cells = total.Culled = 0;
      for (vtkIdType c = 0; c < ncells; ++c)
      {
        const uint8_t f = seen[c].load(std::memory_order_relaxed);
        total.Cells += (f & 2) ? 1 : 0;
        total.Culled += f == 1 ? 1 : 0;
      }
      this->NumberOfCellsRendered = total.Cells;
      this->NumberOfCellsCulled = total.Culled + in.Unseen;
      this->NumberOfSamples = total.Samples;
      this->NumberOfSegmentsComposited = total.Composited;
      this->NumberOfRedundantSamples = total.Redundant;
      overflows = total.Overflows;
      this->CompositeTime = Milliseconds(t2);
    });
  if (overflows > 0)
  {
    vtkWarningMacro("A visibility cycle of " << this->NumberOfCellsInCycles
                                             << " cells had more ray segments than kept at once ("
                                             << overflows
                                             << " early flushes): its order is exact only within "
                                                "each batch.");
  }
  return !aborted;
}

//------------------------------------------------------------------------------
bool vtkBezierVolumeMapper::vtkInternals::RenderReference(vtkBezierVolumeMapper* self,
  const bv::TransferFunctionTable& table, const bv::RenderSettings& settings,
  vtkRenderWindow* abortWindow)
{
  vtkInternals& in = *this;
  bv::Frame& frame = in.Frame;
  const double t0 = vtkTimerLog::GetUniversalTime();
  if (settings.Opacity == bv::OpacityMode::None)
  {
    vtkErrorWithObjectMacro(self,
      "The reference renderer applies to the Physical and PerLayer opacity modes "
      "only (None has no continuous limit); nothing rendered.");
    return false;
  }
  bv::ReferenceSettings ref;
  ref.Opacity = settings.Opacity;
  ref.UnitDistance = settings.UnitDistance;
  ref.Thickness = settings.Thickness;
  ref.Tolerance = self->ReferenceTolerance;
  const double* b = in.Bounds;
  ref.ReferenceLength = std::max(std::hypot(b[1] - b[0], b[3] - b[2], b[5] - b[4]), 1e-300);
  if (!std::isfinite(ref.ReferenceLength))
  {
    ref.ReferenceLength = 1.0;
  }

  const bool trilinear = self->InterpolationMode == TRILINEAR; // structured blocks only
  const double beta = self->Tension;
  const bool limit = self->UseMonotoneLimiter != 0;
  const vtkIdType ncells = in.NumberOfCells();
  const int tileRows = 8;
  const int tiles = (frame.Height + tileRows - 1) / tileRows;
  bool aborted = false;
  vtkBezierVolumeThreads::Run(self->NumberOfThreads,
    [&]()
    {
      // Screen boxes, and for each row tile the cells that reach it.
      in.CellBoxes(trilinear, beta, limit, nullptr);
      std::vector<std::vector<int64_t>> perTile(static_cast<size_t>(tiles));
      vtkIdType inactive = 0, reached = 0;
      for (vtkIdType c = 0; c < ncells; ++c)
      {
        if (!in.Active[c])
        {
          ++inactive;
          continue;
        }
        const bv::PixelRect r = in.Box[c].Rect();
        if (r.Empty())
          continue;
        ++reached; // its box lies in the frame: it reaches at least one tile
        for (int t = r.Y0 / tileRows; t <= (r.Y1 - 1) / tileRows && t < tiles; ++t)
          perTile[t].push_back(c);
      }
      self->NumberOfCellsSkipped = inactive;
      self->SetupTime = Milliseconds(t0);
      self->UpdateProgress(0.05);

      const double t2 = vtkTimerLog::GetUniversalTime();
      struct Worker
      {
        bv::ReferenceRenderer Renderer;
        std::vector<bv::ReferenceCell> Cells;
        std::vector<int64_t> Local;
        std::vector<double> Scratch;
        bv::RenderStatistics Stats;
      };
      vtkSMPThreadLocal<Worker> workers;
      const int chunks = std::max(1, std::min(50, tiles));
      for (int chunk = 0; chunk < chunks && !aborted; ++chunk)
      {
        const int begin = tiles * chunk / chunks, end = tiles * (chunk + 1) / chunks;
        vtkSMPTools::For(begin, end, 1,
          [&](vtkIdType t0_, vtkIdType t1_)
          {
            Worker& w = workers.Local();
            double ctrl[256];
            for (vtkIdType t = t0_; t < t1_; ++t)
            {
              const std::vector<int64_t>& cand = perTile[t];
              const int y0 = static_cast<int>(t) * tileRows;
              const bv::PixelRect rows{ 0, y0, frame.Width, y0 + tileRows };
              w.Cells.clear();
              w.Local.clear();
              for (int64_t c : cand)
              {
                if (in.ControlPoints(c, trilinear, beta, limit, ctrl, w.Scratch))
                {
                  bv::SplitReferenceCell(ctrl, frame, w.Cells);
                }
              }
              for (size_t i = 0; i < w.Cells.size(); ++i)
              {
                if (!w.Cells[i].Box.Intersect(rows).Empty())
                {
                  w.Local.push_back(static_cast<int64_t>(i));
                }
              }
              w.Renderer.RenderRows(
                w.Cells, w.Local, table, ref, frame, y0, y0 + tileRows, w.Stats);
            }
          });
        self->UpdateProgress(0.05 + 0.95 * (chunk + 1) / chunks);
        if ((abortWindow && abortWindow->CheckAbortStatus()) || self->GetAbortExecute())
        {
          aborted = true;
        }
      }
      bv::RenderStatistics total;
      for (const Worker& w : workers)
        total.Add(w.Stats);
      // Cells rendered: those reaching a tile (RenderRows counts cell-tile pairs).
      self->NumberOfCellsRendered = reached;
      self->NumberOfCellsCulled = ncells - inactive - reached;
      self->NumberOfSamples = total.Samples;
      self->NumberOfSegmentsComposited = total.Composited;
      self->CompositeTime = Milliseconds(t2);
    });
  return !aborted;
}

//------------------------------------------------------------------------------
bool vtkBezierVolumeMapper::SetupFrame(
  int width, int height, vtkMatrix4x4* worldToView, vtkMatrix4x4* projection)
{
  try
  {
    this->Internals->Frame.Setup(width, height, ToGlm(worldToView), ToGlm(projection));
    return true;
  }
  catch (const std::exception& e)
  {
    this->Internals->Frame = bv::Frame();
    vtkErrorMacro("Cannot allocate a " << width << " x " << height << " image (" << e.what()
                                       << "); nothing rendered.");
    return false;
  }
}

//------------------------------------------------------------------------------
bool vtkBezierVolumeMapper::GuardedRenderFrame(
  vtkVolumeProperty* property, vtkRenderWindow* abortWindow)
{
  try
  {
    return this->RenderFrame(property, abortWindow);
  }
  catch (const std::exception& e)
  {
    // The input cache and the per-frame state may be partial: drop both, draw nothing.
    this->Internals->Valid = false;
    this->Internals->Order.clear();
    this->Internals->Cycle.clear();
    std::fill(
      this->Internals->Frame.Color.begin(), this->Internals->Frame.Color.end(), bv::Pixel{});
    vtkErrorMacro("Out of memory while rendering " << this->Internals->NumberOfCells() << " cells ("
                                                   << e.what() << "); nothing rendered.");
    return false;
  }
}

//------------------------------------------------------------------------------
int vtkBezierVolumeMapper::RenderImage(vtkVolumeProperty* property, vtkMatrix4x4* worldToView,
  vtkMatrix4x4* projection, int width, int height, vtkFloatArray* rgba, vtkFloatArray* depth,
  vtkFloatArray* opaqueDepth)
{
  if (!worldToView || !projection || width < 1 || height < 1)
  {
    vtkErrorMacro("RenderImage needs both matrices and a positive image size.");
    return 0;
  }
  if (this->GetNumberOfInputConnections(0) > 0)
  {
    this->Update(); // a window's render updates the input through the volume's bounds
  }
  if (!this->SetupFrame(width, height, worldToView, projection))
  {
    return 0;
  }
  bv::Frame& frame = this->Internals->Frame;
  const size_t n = static_cast<size_t>(width) * height;
  if (opaqueDepth)
  {
    if (opaqueDepth->GetNumberOfValues() != static_cast<vtkIdType>(n))
    {
      vtkErrorMacro("opaqueDepth must hold width * height values.");
      return 0;
    }
    for (size_t i = 0; i < n; ++i)
      frame.OpaqueDepth[i] = opaqueDepth->GetValue(static_cast<vtkIdType>(i));
  }
  this->InvokeEvent(vtkCommand::VolumeMapperRenderStartEvent, nullptr);
  const bool ok = this->GuardedRenderFrame(property, nullptr);
  this->InvokeEvent(vtkCommand::VolumeMapperRenderEndEvent, nullptr);
  if (rgba)
  {
    rgba->SetNumberOfComponents(4);
    rgba->SetNumberOfTuples(static_cast<vtkIdType>(n));
    float* o = rgba->GetPointer(0);
    for (size_t i = 0; i < n; ++i)
    {
      const bv::Pixel& p = frame.Color[i];
      o[4 * i] = p.R;
      o[4 * i + 1] = p.G;
      o[4 * i + 2] = p.B;
      o[4 * i + 3] = p.A;
    }
  }
  if (depth)
  {
    depth->SetNumberOfComponents(1);
    depth->SetNumberOfTuples(static_cast<vtkIdType>(n));
    for (size_t i = 0; i < n; ++i)
    {
      const float d = frame.FrontDepth[i];
      depth->SetValue(static_cast<vtkIdType>(i), std::isfinite(d) ? d : VTK_FLOAT_MAX);
    }
  }
  this->UpdateProgress(1.0);
  return ok ? 1 : 0;
}

//------------------------------------------------------------------------------
void vtkBezierVolumeMapper::Render(vtkRenderer* ren, vtkVolume* vol)
{
  if (!ren || !vol || !ren->GetRenderWindow())
  {
    return;
  }
  this->InvokeEvent(vtkCommand::VolumeMapperRenderStartEvent, nullptr);
  this->Timer->StartTimer();
  const float oldDistance = this->ImageSampleDistance;
  if (this->AutoAdjustSampleDistances && this->LastRenderTime > 0.0)
  {
    const double allocated = vol->GetAllocatedRenderTime();
    if (allocated > 0.0)
    {
      float d =
        static_cast<float>(this->ImageSampleDistance * std::sqrt(this->LastRenderTime / allocated));
      d = std::min(std::max(d, this->MinimumImageSampleDistance), this->MaximumImageSampleDistance);
      this->ImageSampleDistance = d;
    }
  }
  int vw = 0, vh = 0, vx = 0, vy = 0;
  ren->GetTiledSizeAndOrigin(&vw, &vh, &vx, &vy);
  const int width = std::max(1, static_cast<int>(vw / this->ImageSampleDistance));
  const int height = std::max(1, static_cast<int>(vh / this->ImageSampleDistance));

  vtkCamera* cam = ren->GetActiveCamera();
  vtkNew<vtkMatrix4x4> worldToView;
  vtkMatrix4x4::Multiply4x4(cam->GetModelViewTransformMatrix(), vol->GetMatrix(), worldToView);
  vtkMatrix4x4* proj = cam->GetProjectionTransformMatrix(ren->GetTiledAspectRatio(), -1, 1);
  if (!this->SetupFrame(width, height, worldToView, proj))
  {
    return;
  }
  bv::Frame& frame = this->Internals->Frame;

  // Opaque geometry already drawn: the z-buffer, as view depth at each image pixel's centre.
  if (ren->GetNumberOfPropsRendered() > 0)
  {
    vtkNew<vtkFloatArray> z;
    if (ren->GetRenderWindow()->GetZbufferData(vx, vy, vx + vw - 1, vy + vh - 1, z) &&
      z->GetNumberOfValues() >= static_cast<vtkIdType>(vw) * vh)
    {
      const glm::dmat4 inv = glm::inverse(frame.ViewToClip);
      const float* zb = z->GetPointer(0);
      for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
        {
          const int sx = std::min(vw - 1, static_cast<int>((x + 0.5) * vw / width));
          const int sy = std::min(vh - 1, static_cast<int>((y + 0.5) * vh / height));
          const double zw = zb[static_cast<size_t>(sy) * vw + sx];
          if (zw >= 1.0)
            continue;
          const glm::dvec4 p = inv *
            glm::dvec4(
              2.0 * (x + 0.5) / width - 1.0, 2.0 * (y + 0.5) / height - 1.0, 2.0 * zw - 1.0, 1.0);
          frame.OpaqueDepth[static_cast<size_t>(y) * width + x] = static_cast<float>(-p.z / p.w);
        }
    }
  }

  // Progress observers may run a GUI's event loop while the frame is computed (ParaView's
  // progress bar repaints at once), and Qt's composition of its OpenGL widgets then changes
  // the current context and its state (framebuffer bindings, viewport, blending) behind VTK's
  // back: the image would be drawn into Qt's framebuffer and lost. VTK's state is kept here and
  // put back, in VTK's context, before the image is drawn.
  vtkOpenGLRenderWindow* glWindow = vtkOpenGLRenderWindow::SafeDownCast(ren->GetRenderWindow());
  if (glWindow)
  {
    glWindow->GetState()->Push();
  }
  const bool ok = this->GuardedRenderFrame(vol->GetProperty(), ren->GetRenderWindow());
  if (glWindow)
  {
    glWindow->MakeCurrent();
    glWindow->GetState()->Pop();
  }
  if (ok && !ren->GetRenderWindow()->GetAbortRender())
  {
    const double t3 = vtkTimerLog::GetUniversalTime();
    int memory[2] = { 32, 32 };
    while (memory[0] < width)
      memory[0] *= 2;
    while (memory[1] < height)
      memory[1] *= 2;
    std::vector<unsigned char>& image = this->Internals->Image;
    image.assign(static_cast<size_t>(memory[0]) * memory[1] * 4, 0);
    auto byte = [](float v)
    { return static_cast<unsigned char>(std::min(std::max(v, 0.f), 1.f) * 255.f + 0.5f); };
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x)
      {
        const bv::Pixel& p = frame.Color[static_cast<size_t>(y) * width + x];
        unsigned char* o = &image[(static_cast<size_t>(y) * memory[0] + x) * 4];
        o[0] = byte(p.R);
        o[1] = byte(p.G);
        o[2] = byte(p.B);
        o[3] = byte(p.A);
      }
    int viewportSize[2] = { width, height };
    int inUse[2] = { width, height };
    int origin[2] = { 0, 0 };
    // Drawn in front of everything: the depth test against opaque geometry is already done.
    if (this->ImageDisplayHelper)
    {
      this->ImageDisplayHelper->RenderTexture(
        vol, ren, memory, viewportSize, inUse, origin, 0.0001f, image.data());
    }
    else
    {
      vtkErrorMacro("No image display helper (is VTK::RenderingOpenGL2 initialised?).");
    }
    this->DisplayTime = Milliseconds(t3);
    this->Timer->StopTimer();
    this->LastRenderTime = this->Timer->GetElapsedTime();
  }
  else
  {
    this->ImageSampleDistance = oldDistance;
  }
  this->InvokeEvent(vtkCommand::VolumeMapperRenderEndEvent, nullptr);
  this->UpdateProgress(1.0);
}

//------------------------------------------------------------------------------
void vtkBezierVolumeMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent
     << "InterpolationMode: " << (this->InterpolationMode == TRICUBIC ? "Tricubic" : "Trilinear")
     << "\n";
  os << indent << "Tension: " << this->Tension << "\n";
  os << indent << "UseMonotoneLimiter: " << this->UseMonotoneLimiter << "\n";
  os << indent << "StepScale: " << this->StepScale << "\n";
  os << indent << "MaximumStepsPerAxis: " << this->MaximumStepsPerAxis << "\n";
  os << indent << "SkipTransparentCells: " << this->SkipTransparentCells << "\n";
  os << indent << "OpacityMode: "
     << (this->OpacityMode == PHYSICAL ? "Physical"
                                       : (this->OpacityMode == PER_LAYER ? "PerLayer" : "None"))
     << "\n";
  os << indent << "UseThicknessCorrection: " << this->UseThicknessCorrection << "\n";
  os << indent << "Gamma: " << this->Gamma << "\n";
  os << indent
     << "RenderMethod: " << (this->RenderMethod == REFERENCE ? "Reference" : "ForwardDifferences")
     << "\n";
  os << indent << "ReferenceTolerance: " << this->ReferenceTolerance << "\n";
  os << indent << "SortMode: " << (this->SortMode == SORT_MIN_Z ? "MinZ" : "Topological") << "\n";
  os << indent << "VectorMode: " << (this->VectorMode == MAGNITUDE ? "Magnitude" : "Component")
     << "\n";
  os << indent << "VectorComponent: " << this->VectorComponent << "\n";
  os << indent << "ImageSampleDistance: " << this->ImageSampleDistance << "\n";
  os << indent << "MinimumImageSampleDistance: " << this->MinimumImageSampleDistance << "\n";
  os << indent << "MaximumImageSampleDistance: " << this->MaximumImageSampleDistance << "\n";
  os << indent << "AutoAdjustSampleDistances: " << this->AutoAdjustSampleDistances << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
  os << indent << "Last render statistics:\n";
  os << indent << "  CellsRendered: " << this->NumberOfCellsRendered << "\n";
  os << indent << "  CellsCulled: " << this->NumberOfCellsCulled << "\n";
  os << indent << "  CellsSkipped: " << this->NumberOfCellsSkipped << "\n";
  os << indent << "  CellsTransparent: " << this->NumberOfCellsTransparent << "\n";
  os << indent << "  Samples: " << this->NumberOfSamples << "\n";
  os << indent << "  SegmentsComposited: " << this->NumberOfSegmentsComposited << "\n";
  os << indent << "  RedundantSamples: " << this->NumberOfRedundantSamples << "\n";
  os << indent << "  CellsInCycles: " << this->NumberOfCellsInCycles << "\n";
  os << indent << "  JoinedFaces: " << this->NumberOfJoinedFaces << "\n";
  os << indent << "  SetupTime (ms): " << this->SetupTime << "\n";
  os << indent << "  SortTime (ms): " << this->SortTime << "\n";
  os << indent << "  CompositeTime (ms): " << this->CompositeTime << "\n";
  os << indent << "  DisplayTime (ms): " << this->DisplayTime << "\n";
}
