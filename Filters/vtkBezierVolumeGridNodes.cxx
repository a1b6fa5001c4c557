// SPDX-License-Identifier: BSD-3-Clause
#include "vtkBezierVolumeGridNodes.h"

#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkDataSetAttributes.h"
#include "vtkDoubleArray.h"
#include "vtkFloatArray.h"
#include "vtkObject.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkSetGet.h"
#include "vtkStructuredGrid.h"
#include "vtkUnsignedCharArray.h"

#include "bvCatmullRom.h"

#include <cmath>

//------------------------------------------------------------------------------
vtkIdType vtkBezierVolumeGridNodes::GetNumberOfCells() const
{
  return static_cast<vtkIdType>(this->Dimensions[0] - 1) * (this->Dimensions[1] - 1) *
    (this->Dimensions[2] - 1);
}

//------------------------------------------------------------------------------
bool vtkBezierVolumeGridNodes::Initialize(
  vtkStructuredGrid* grid, const std::vector<vtkDataArray*>& arrays, vtkObject* reporter)
{
  if (!this->CheckGrid(grid, reporter))
  {
    return false;
  }
  const vtkIdType nPoints = grid->GetNumberOfPoints();
  this->Referenced = false;
  int nc = 3;
  for (vtkDataArray* a : arrays)
  {
    nc += a->GetNumberOfComponents();
  }
  this->NumberOfChannels = nc;
  this->Values.resize(static_cast<size_t>(nPoints) * nc);
  vtkDataArray* coords = grid->GetPoints()->GetData();
  for (vtkIdType p = 0; p < nPoints; ++p)
  {
    double* v = &this->Values[static_cast<size_t>(p) * nc];
    coords->GetTuple(p, v);
    int ch = 3;
    for (vtkDataArray* a : arrays)
    {
      for (int c = 0; c < a->GetNumberOfComponents(); ++c)
      {
        v[ch++] = a->GetComponent(p, c);
      }
    }
  }
  this->Classify(grid);
  return true;
}

//------------------------------------------------------------------------------
bool vtkBezierVolumeGridNodes::CheckGrid(vtkStructuredGrid* grid, vtkObject* reporter)
{
  this->SkippedCells = this->InvertedCells = 0;
  grid->GetDimensions(this->Dimensions);
  const vtkIdType nPoints = grid->GetNumberOfPoints();
  if (nPoints == 0 || !grid->GetPoints())
  {
    vtkErrorWithObjectMacro(reporter, "The structured grid is empty: no points, no cells.");
    return false;
  }
  const int* d = this->Dimensions;
  if (d[0] < 2 || d[1] < 2 || d[2] < 2)
  {
    vtkErrorWithObjectMacro(reporter,
      "The structured grid has dimensions ("
        << d[0] << ", " << d[1] << ", " << d[2]
        << "): hexahedral cells need at least 2 points along "
           "each of i, j and k (a 1-D or 2-D grid has no volume).");
    return false;
  }
  if (static_cast<vtkIdType>(d[0]) * d[1] * d[2] != nPoints)
  {
    vtkErrorWithObjectMacro(
      reporter, "The structured grid's dimensions do not match its " << nPoints << " points.");
    return false;
  }

  return true;
}

//------------------------------------------------------------------------------
void vtkBezierVolumeGridNodes::Classify(vtkStructuredGrid* grid)
{
  const int* d = this->Dimensions;
  const int nc = this->NumberOfChannels;
  const vtkIdType nPoints = grid->GetNumberOfPoints();
  this->NodeValid.assign(static_cast<size_t>(nPoints), 1);
  vtkUnsignedCharArray* pointGhosts = grid->GetPointData()->GetGhostArray();
  for (vtkIdType p = 0; p < nPoints; ++p)
  {
    bool ok = true;
    for (int c = 0; c < nc && ok; ++c)
    {
      ok = std::isfinite(this->Value(p, c));
    }
    if (pointGhosts && (pointGhosts->GetValue(p) & vtkDataSetAttributes::HIDDENPOINT))
    {
      ok = false;
    }
    this->NodeValid[static_cast<size_t>(p)] = ok ? 1 : 0;
  }

  // Cells: emitted where all corners are valid and the cell is neither a ghost nor hidden.
  const vtkIdType nCells = this->GetNumberOfCells();
  this->CellEmitted.assign(static_cast<size_t>(nCells), 0);
  vtkUnsignedCharArray* cellGhosts = grid->GetCellData()->GetGhostArray();
  std::vector<double> det(static_cast<size_t>(nCells), 0.0);
  std::vector<double> scale(static_cast<size_t>(nCells), 0.0);
  vtkIdType positive = 0, negative = 0;
  for (int ck = 0; ck < d[2] - 1; ++ck)
    for (int cj = 0; cj < d[1] - 1; ++cj)
      for (int ci = 0; ci < d[0] - 1; ++ci)
      {
        const vtkIdType cell = this->GetInputCellId(ci, cj, ck);
        if (cellGhosts &&
          (cellGhosts->GetValue(cell) &
            (vtkDataSetAttributes::DUPLICATECELL | vtkDataSetAttributes::HIDDENCELL)))
        {
          continue;
        }
        bool ok = true;
        for (int c = 0; c < 2; ++c)
          for (int b = 0; b < 2; ++b)
            for (int a = 0; a < 2; ++a)
              ok = ok && this->IsNodeValid(ci + a, cj + b, ck + c);
        if (!ok)
        {
          ++this->SkippedCells;
          continue;
        }
        this->CellEmitted[static_cast<size_t>(cell)] = 1;
        // Trilinear Jacobian at the cell centre (averaged edge vectors along i, j, k) gives the
        // cell's orientation; the corner Jacobians (the three edges leaving each corner) must
        // agree with it, else the cell is folded.
        auto det3 = [](const double e[3][3])
        {
          return e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) -
            e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0]) +
            e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0]);
        };
        double e[3][3] = { { 0, 0, 0 }, { 0, 0, 0 }, { 0, 0, 0 } };
        for (int c = 0; c < 2; ++c)
          for (int b = 0; b < 2; ++b)
            for (int a = 0; a < 2; ++a)
            {
              const vtkIdType node = this->NodeId(ci + a, cj + b, ck + c);
              const double p[3] = { this->Value(node, 0), this->Value(node, 1),
                this->Value(node, 2) };
              const double s[3] = { a ? 0.25 : -0.25, b ? 0.25 : -0.25, c ? 0.25 : -0.25 };
              for (int x = 0; x < 3; ++x)
                for (int axis = 0; axis < 3; ++axis)
                  e[axis][x] += s[axis] * p[x];
            }
        double dj = det3(e);
        double len = 1.0;
        for (auto& axis : e)
          len *= std::sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
        for (int corner = 0; corner < 8; ++corner)
        {
          const int abc[3] = { corner & 1, (corner >> 1) & 1, (corner >> 2) & 1 };
          const vtkIdType n0 = this->NodeId(ci + abc[0], cj + abc[1], ck + abc[2]);
          const double p0[3] = { this->Value(n0, 0), this->Value(n0, 1), this->Value(n0, 2) };
          double ec[3][3];
          for (int axis = 0; axis < 3; ++axis)
          {
            int n[3] = { abc[0], abc[1], abc[2] };
            n[axis] = 1 - n[axis];
            const vtkIdType n1 = this->NodeId(ci + n[0], cj + n[1], ck + n[2]);
            const double p1[3] = { this->Value(n1, 0), this->Value(n1, 1), this->Value(n1, 2) };
            const double sign = abc[axis] ? -1.0 : 1.0;
            for (int x = 0; x < 3; ++x)
              ec[axis][x] = sign * (p1[x] - p0[x]);
          }
          const double dc = det3(ec);
          if (dc * dj <= 0.0)
          {
            dj = 0.0; // folded: counts as inverted whatever the orientation
          }
        }
        det[static_cast<size_t>(cell)] = dj;
        scale[static_cast<size_t>(cell)] = len;
        positive += dj > 0 ? 1 : 0;
        negative += dj < 0 ? 1 : 0;
      }
  const double orientation = positive >= negative ? 1.0 : -1.0;
  for (vtkIdType cell = 0; cell < nCells; ++cell)
  {
    if (this->CellEmitted[static_cast<size_t>(cell)] &&
      !(orientation * det[static_cast<size_t>(cell)] > 1e-12 * scale[static_cast<size_t>(cell)]))
    {
      ++this->InvertedCells;
    }
  }
}

//------------------------------------------------------------------------------
void vtkBezierVolumeGridNodes::Source::Set(vtkDataArray* a)
{
  this->A = a;
  this->Components = a->GetNumberOfComponents();
  this->F = nullptr;
  this->D = nullptr;
  if (auto f = vtkFloatArray::FastDownCast(a))
  {
    this->F = f->GetPointer(0);
  }
  else if (auto dd = vtkDoubleArray::FastDownCast(a))
  {
    this->D = dd->GetPointer(0);
  }
}

//------------------------------------------------------------------------------
double vtkBezierVolumeGridNodes::Source::ComponentOf(vtkIdType p, int c) const
{
  return this->A->GetComponent(p, c);
}

//------------------------------------------------------------------------------
bool vtkBezierVolumeGridNodes::InitializeReferences(
  vtkStructuredGrid* grid, vtkDataArray* scalars, int component, vtkObject* reporter)
{
  if (!this->CheckGrid(grid, reporter))
  {
    return false;
  }
  if (!scalars || scalars->GetNumberOfTuples() != grid->GetNumberOfPoints())
  {
    vtkErrorWithObjectMacro(reporter, "The scalars do not match the grid's points.");
    return false;
  }
  this->Referenced = true;
  this->Values.clear();
  this->Values.shrink_to_fit();
  this->NumberOfChannels = 4;
  this->Coordinates.Set(grid->GetPoints()->GetData());
  this->Scalars.Set(scalars);
  this->Component = component < scalars->GetNumberOfComponents() ? component : 0;
  this->Classify(grid);
  return true;
}

//------------------------------------------------------------------------------
namespace
{
// A cell's 4 x 4 x 4 node window of nc channels from the node ids first + a + sj b + sk c:
// readNode(p, node) fills the channels of valid node p; invalid nodes are zeros.
template <typename ReadNode>
void GatherWindow(const uint8_t* nodeValid, vtkIdType first, vtkIdType sj, vtkIdType sk, int nc,
  double* window, uint8_t* valid, ReadNode&& readNode)
{
  for (int c = 0; c < 4; ++c)
    for (int b = 0; b < 4; ++b)
    {
      const vtkIdType row = first + sj * b + sk * c;
      for (int a = 0; a < 4; ++a)
      {
        const int w = a + 4 * b + 16 * c;
        double* node = window + static_cast<size_t>(w) * nc;
        valid[w] = nodeValid[row + a];
        if (valid[w])
          readNode(row + a, node);
        else
          std::fill(node, node + nc, 0.0);
      }
    }
}
}

//------------------------------------------------------------------------------
template <typename Function>
bool vtkBezierVolumeGridNodes::WithDirectNodes(Function&& f) const
{
  const Source& xyz = this->Coordinates;
  const Source& sc = this->Scalars;
  if (!(this->Referenced && (xyz.F || xyz.D) && (sc.F || sc.D) && this->Component >= 0 &&
        this->Component < sc.Components))
    return false;
  const int cs = xyz.Components, ss = sc.Components, comp = this->Component;
  auto typed = [&](const auto* coordinates, const auto* scalars)
  {
    f(
      [=](vtkIdType p, double* node)
      {
        const auto* x = coordinates + p * cs;
        node[0] = static_cast<double>(x[0]);
        node[1] = static_cast<double>(x[1]);
        node[2] = static_cast<double>(x[2]);
        node[3] = static_cast<double>(scalars[p * ss + comp]);
      });
  };
  if (xyz.F && sc.F)
    typed(xyz.F, sc.F);
  else if (xyz.F)
    typed(xyz.F, sc.D);
  else if (sc.F)
    typed(xyz.D, sc.F);
  else
    typed(xyz.D, sc.D);
  return true;
}

void vtkBezierVolumeGridNodes::CellCorners(int ci, int cj, int ck, double out[32]) const
{
  const vtkIdType sj = this->Dimensions[0],
                  sk = static_cast<vtkIdType>(this->Dimensions[0]) * this->Dimensions[1];
  const vtkIdType first = this->NodeId(ci, cj, ck);
  const vtkIdType ids[8] = { first, first + 1, first + sj, first + sj + 1, first + sk,
    first + sk + 1, first + sk + sj, first + sk + sj + 1 };
  auto direct = [&](auto&& readNode)
  {
    for (int n = 0; n < 8; ++n)
      readNode(ids[n], out + 4 * n);
  };
  if (this->WithDirectNodes(direct))
    return;
  for (int n = 0; n < 8; ++n)
    for (int ch = 0; ch < 4; ++ch)
      out[4 * n + ch] = this->Value(ids[n], ch);
}

bool vtkBezierVolumeGridNodes::CellControlPoints(int ci, int cj, int ck, double beta,
  const uint8_t* limitChannel, double* out, std::vector<double>& scratch,
  bv::ControlPointCache& cache) const
{
  const int* dims = this->Dimensions;
  const bool limitData = limitChannel && limitChannel[3] != 0;
  bool done = false;
  // The interior path on directly read nodes (the mapper's input), as CellControlPoints takes it.
  auto central = [&](auto&& readNode)
  {
    const vtkIdType sj = dims[0], sk = static_cast<vtkIdType>(dims[0]) * dims[1];
    const vtkIdType first = this->NodeId(ci - 1, cj - 1, ck - 1);
    const uint8_t* nodeValid = this->NodeValid.data();
    // Node layer c of the window (16 nodes); false if one is not valid.
    auto gather = [&](int c)
    {
      for (int b = 0; b < 4; ++b)
        for (int a = 0; a < 4; ++a)
        {
          const vtkIdType p = first + a + sj * b + sk * c;
          if (!nodeValid[p])
            return false;
          readNode(p, cache.Window + 4 * (a + 4 * b + 16 * c));
        }
      return true;
    };
    int step = 0, c0 = 0, c1 = 4;
    if (cache.NextAlongK(this, ci, cj, ck, beta, limitData, step))
    {
      // Three layers kept (the cell before had all its nodes valid): the new one alone.
      c0 = cache.Move(step);
      c1 = c0 + 1;
    }
    for (int c = c0; c < c1; ++c)
      if (!gather(c))
      {
        cache.Reset();
        return; // not the interior path: CellControlPoints below
      }
    cache.Finish(this, ci, cj, ck, beta, limitData, c0, c1, out);
    done = true;
  };
  // (An invalid corner is an invalid window node: CellControlPoints then says so.)
  if (this->WindowInGrid(ci, cj, ck) && !bv::LimitsGeometry(limitChannel) &&
    this->WithDirectNodes(central) && done)
    return true;
  return this->CellControlPoints(ci, cj, ck, beta, limitChannel, out, scratch);
}

bool vtkBezierVolumeGridNodes::CellControlPoints(int ci, int cj, int ck, double beta,
  const uint8_t* limitChannel, double* out, std::vector<double>& scratch) const
{
  const int nc = this->NumberOfChannels;
  const int* dims = this->Dimensions;
  if (this->WindowInGrid(ci, cj, ck))
  {
    // A cell whose 4 x 4 x 4 window lies inside the grid (nearly all): the nodes by their ids
    // from the window's first one, without the bounds tests of the general path (the same
    // values and validity, so the same control points).
    const vtkIdType sj = dims[0], sk = static_cast<vtkIdType>(dims[0]) * dims[1];
    const vtkIdType first = this->NodeId(ci - 1, cj - 1, ck - 1);
    for (int c = 1; c <= 2; ++c)
      for (int b = 1; b <= 2; ++b)
        for (int a = 1; a <= 2; ++a)
          if (!this->NodeValid[first + a + sj * b + sk * c])
            return false;
    scratch.resize(64 * static_cast<size_t>(nc));
    uint8_t valid[64];
    // Referenced float or double arrays and one scalar component (the mapper's input): read
    // directly, without GatherNode's tests per node (a third of a small cell's control points).
    const uint8_t* nodeValid = this->NodeValid.data();
    // Four channels (referenced nodes always have them), a constant for the compiler.
    auto gather = [&](auto&& readNode)
    { GatherWindow(nodeValid, first, sj, sk, 4, scratch.data(), valid, readNode); };
    if (!this->WithDirectNodes(gather))
      GatherWindow(nodeValid, first, sj, sk, nc, scratch.data(), valid,
        [this](vtkIdType p, double* node) { this->GatherNode(p, node); });
    bv::CellControlPoints(scratch.data(), valid, nc, beta, limitChannel, out);
    return true;
  }
  auto values = [this](int i, int j, int k, double* node)
  { this->GatherNode(this->NodeId(i, j, k), node); };
  auto valid = [this](int i, int j, int k) { return this->IsNodeValid(i, j, k); };
  return bv::GridCellControlPointsOfNodes(
    this->Dimensions, ci, cj, ck, nc, beta, limitChannel, values, valid, out, scratch);
}
