// SPDX-License-Identifier: BSD-3-Clause
#include "vtkStructuredGridToBezierHexahedra.h"

#include "vtkBezierVolumeGridNodes.h"
#include "vtkBezierVolumeThreads.h"
#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCommand.h"
#include "vtkDataArraySelection.h"
#include "vtkDoubleArray.h"
#include "vtkFloatArray.h"
#include "vtkHigherOrderHexahedron.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkSMPTools.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkStructuredGrid.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"

#include "bvCatmullRom.h"

#include <algorithm>
#include <array>
#include <vector>

vtkStandardNewMacro(vtkStructuredGridToBezierHexahedra);

//------------------------------------------------------------------------------
vtkStructuredGridToBezierHexahedra::vtkStructuredGridToBezierHexahedra()
  : Tension(1.0)
  , Degree(3)
  , UseMonotoneLimiter(false)
  , PointDataArraySelection(vtkDataArraySelection::New())
  , NumberOfSkippedCells(0)
  , NumberOfInvertedCells(0)
{
  this->PointDataArraySelection->SetUnknownArraySetting(0);
  this->PointDataArraySelection->AddObserver(
    vtkCommand::ModifiedEvent, this, &vtkStructuredGridToBezierHexahedra::Modified);
}

//------------------------------------------------------------------------------
vtkStructuredGridToBezierHexahedra::~vtkStructuredGridToBezierHexahedra()
{
  this->PointDataArraySelection->Delete();
}

//------------------------------------------------------------------------------
void vtkStructuredGridToBezierHexahedra::SetDegree(int degree)
{
  const int d = degree <= 1 ? 1 : 3;
  if (d != degree)
  {
    vtkWarningMacro("Degree " << degree << " is not supported; using " << d << " (1 or 3).");
  }
  if (d != this->Degree)
  {
    this->Degree = d;
    this->Modified();
  }
}

//------------------------------------------------------------------------------
vtkMTimeType vtkStructuredGridToBezierHexahedra::GetMTime()
{
  return std::max(this->Superclass::GetMTime(), this->PointDataArraySelection->GetMTime());
}

//------------------------------------------------------------------------------
int vtkStructuredGridToBezierHexahedra::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkStructuredGrid");
  return 1;
}

//------------------------------------------------------------------------------
int vtkStructuredGridToBezierHexahedra::RequestUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkInformation* inInfo = inputVector[0]->GetInformationObject(0);
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  using SDDP = vtkStreamingDemandDrivenPipeline;
  const int piece = outInfo->Get(SDDP::UPDATE_PIECE_NUMBER());
  const int pieces = outInfo->Get(SDDP::UPDATE_NUMBER_OF_PIECES());
  const int ghosts = outInfo->Get(SDDP::UPDATE_NUMBER_OF_GHOST_LEVELS());
  inInfo->Set(SDDP::UPDATE_PIECE_NUMBER(), piece);
  inInfo->Set(SDDP::UPDATE_NUMBER_OF_PIECES(), pieces);
  // One more ghost layer than asked for: the tangents at a piece's boundary need it.
  inInfo->Set(SDDP::UPDATE_NUMBER_OF_GHOST_LEVELS(), ghosts + 1);
  return 1;
}

namespace
{
// Output array for the control values of an input array: floating types keep their type,
// integer data (which Catmull-Rom makes fractional) becomes double.
vtkSmartPointer<vtkDataArray> NewControlArray(vtkDataArray* in)
{
  vtkSmartPointer<vtkDataArray> out;
  if (in->GetDataType() == VTK_FLOAT)
  {
    out = vtkSmartPointer<vtkFloatArray>::New();
  }
  else
  {
    out = vtkSmartPointer<vtkDoubleArray>::New();
  }
  out->SetName(in->GetName());
  out->SetNumberOfComponents(in->GetNumberOfComponents());
  for (int c = 0; c < in->GetNumberOfComponents(); ++c)
  {
    if (const char* name = in->GetComponentName(c))
    {
      out->SetComponentName(c, name);
    }
  }
  return out;
}
} // namespace

//------------------------------------------------------------------------------
int vtkStructuredGridToBezierHexahedra::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkStructuredGrid* input = vtkStructuredGrid::GetData(inputVector[0], 0);
  vtkUnstructuredGrid* output = vtkUnstructuredGrid::GetData(outputVector, 0);
  this->NumberOfSkippedCells = 0;
  this->NumberOfInvertedCells = 0;
  if (!input || !output)
  {
    vtkErrorMacro("Input must be a vtkStructuredGrid.");
    return 0;
  }
  output->GetFieldData()->PassData(input->GetFieldData());

  // Selected numeric point arrays (never the ghost array) become data channels.
  vtkPointData* inPD = input->GetPointData();
  std::vector<vtkDataArray*> arrays;
  for (int a = 0; a < inPD->GetNumberOfArrays(); ++a)
  {
    vtkDataArray* array = inPD->GetArray(a);
    const char* name = inPD->GetArrayName(a);
    if (!array || !name || array == inPD->GetGhostArray())
    {
      continue;
    }
    // An empty selection converts every array; once arrays are named, only the enabled ones.
    vtkDataArraySelection* selection = this->PointDataArraySelection;
    if (selection->GetNumberOfArrays() == 0 || selection->ArrayIsEnabled(name))
    {
      arrays.push_back(array);
    }
  }

  vtkBezierVolumeGridNodes nodes;
  if (!nodes.Initialize(input, arrays, this))
  {
    return 1; // the reason has been reported; the output stays empty
  }
  this->NumberOfSkippedCells = nodes.GetNumberOfSkippedCells();
  this->NumberOfInvertedCells = nodes.GetNumberOfInvertedCells();
  if (this->NumberOfSkippedCells > 0)
  {
    vtkWarningMacro(<< this->NumberOfSkippedCells << " of " << nodes.GetNumberOfCells()
                    << " cells touch blanked, NaN or infinite points and were not converted.");
  }
  if (this->NumberOfInvertedCells > 0)
  {
    vtkWarningMacro(<< this->NumberOfInvertedCells << " of " << nodes.GetNumberOfCells()
                    << " cells are inverted or of zero volume (kept).");
  }

  const int* dims = nodes.GetDimensions();
  const int cellDims[3] = { dims[0] - 1, dims[1] - 1, dims[2] - 1 };
  const int nc = nodes.GetNumberOfChannels();
  const int degree = this->Degree;
  const int order = degree; // points per cell edge minus one
  const int npc = (order + 1) * (order + 1) * (order + 1);
  const int lat[3] = { order * cellDims[0] + 1, order * cellDims[1] + 1, order * cellDims[2] + 1 };
  const vtkIdType latticeSize = static_cast<vtkIdType>(lat[0]) * lat[1] * lat[2];

  // Per-cell local index (a, b, c) -> position in VTK's point order for this degree.
  std::vector<int> vtkOrder(npc);
  {
    const int ord[3] = { order, order, order };
    for (int c = 0; c <= order; ++c)
      for (int b = 0; b <= order; ++b)
        for (int a = 0; a <= order; ++a)
        {
          const int local = a + (order + 1) * (b + (order + 1) * c);
          vtkOrder[local] =
            degree == 3 ? vtkHigherOrderHexahedron::PointIndexFromIJK(a, b, c, ord) : -1;
        }
    if (degree == 1)
    {
      // VTK_HEXAHEDRON: (0,0,0) (1,0,0) (1,1,0) (0,1,0), then the same at k = 1.
      const int hex[8] = { 0, 1, 3, 2, 4, 5, 7, 6 };
      for (int local = 0; local < 8; ++local)
        vtkOrder[local] = hex[local];
    }
  }

  // The shared lattice of control values, all channels interleaved.
  std::vector<double> lattice;
  std::vector<uint8_t> used(static_cast<size_t>(latticeSize), 0);
  try
  {
    lattice.assign(static_cast<size_t>(latticeSize) * nc, 0.0);
  }
  catch (const std::bad_alloc&)
  {
    vtkErrorMacro("Cannot allocate the control lattice of " << latticeSize << " points x " << nc
                                                            << " channels.");
    return 0;
  }
  std::vector<uint8_t> limit(static_cast<size_t>(nc), 0);
  if (this->UseMonotoneLimiter)
  {
    std::fill(limit.begin() + 3, limit.end(), 1);
  }
  const double beta = this->Tension;

  // Two phases over k-slabs of cells (even, then odd) so that no two threads ever write the
  // same shared control point; within a slab one thread owns every cell.
  bool aborted = false;
  const int slabsPerPhase[2] = { (cellDims[2] + 1) / 2, cellDims[2] / 2 };
  const int totalSlabs = cellDims[2];
  int slabsDone = 0;
  vtkBezierVolumeThreads::Run(0,
    [&]()
    {
      for (int phase = 0; phase < 2 && !aborted; ++phase)
      {
        const int group = 8; // slabs between progress reports
        for (int first = 0; first < slabsPerPhase[phase] && !aborted; first += group)
        {
          const int last = std::min(first + group, slabsPerPhase[phase]);
          vtkSMPTools::For(first, last,
            [&](vtkIdType begin, vtkIdType end)
            {
              std::vector<double> ctrl(64 * static_cast<size_t>(nc)), scratch;
              for (vtkIdType s = begin; s < end; ++s)
              {
                const int ck = 2 * static_cast<int>(s) + phase;
                for (int cj = 0; cj < cellDims[1]; ++cj)
                  for (int ci = 0; ci < cellDims[0]; ++ci)
                  {
                    if (!nodes.IsCellEmitted(ci, cj, ck))
                    {
                      continue;
                    }
                    if (degree == 3)
                    {
                      nodes.CellControlPoints(ci, cj, ck, beta, limit.data(), ctrl.data(), scratch);
                    }
                    for (int c = 0; c <= order; ++c)
                      for (int b = 0; b <= order; ++b)
                        for (int a = 0; a <= order; ++a)
                        {
                          const vtkIdType L = (order * ci + a) +
                            static_cast<vtkIdType>(lat[0]) *
                              ((order * cj + b) +
                                static_cast<vtkIdType>(lat[1]) * (order * ck + c));
                          double* dst = &lattice[static_cast<size_t>(L) * nc];
                          if (degree == 3)
                          {
                            std::copy_n(&ctrl[(a + 4 * b + 16 * c) * nc], nc, dst);
                          }
                          else
                          {
                            std::copy_n(nodes.GetNode(ci + a, cj + b, ck + c), nc, dst);
                          }
                          used[static_cast<size_t>(L)] = 1;
                        }
                  }
              }
            });
          slabsDone += last - first;
          this->UpdateProgress(0.9 * slabsDone / std::max(totalSlabs, 1));
          aborted = this->GetAbortExecute() != 0;
        }
      }
    });
  if (aborted)
  {
    vtkWarningMacro("Aborted.");
    output->Initialize();
    return 1;
  }

  // Compact: only control points referenced by an emitted cell are written out.
  std::vector<vtkIdType> newId(static_cast<size_t>(latticeSize), -1);
  vtkIdType nOut = 0;
  for (vtkIdType L = 0; L < latticeSize; ++L)
  {
    if (used[static_cast<size_t>(L)])
    {
      newId[static_cast<size_t>(L)] = nOut++;
    }
  }

  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(nOut);
  std::vector<vtkSmartPointer<vtkDataArray>> outArrays;
  for (vtkDataArray* in : arrays)
  {
    auto out = NewControlArray(in);
    out->SetNumberOfTuples(nOut);
    outArrays.push_back(out);
  }
  // Raw pointers: the arrays are ours, double or float (NewControlArray), written in parallel.
  double* pts = vtkDoubleArray::SafeDownCast(points->GetData())->GetPointer(0);
  std::vector<int> width;
  std::vector<double*> dOut;
  std::vector<float*> fOut;
  for (auto& out : outArrays)
  {
    width.push_back(out->GetNumberOfComponents());
    auto* d = vtkDoubleArray::SafeDownCast(out);
    auto* f = vtkFloatArray::SafeDownCast(out);
    dOut.push_back(d ? d->GetPointer(0) : nullptr);
    fOut.push_back(f ? f->GetPointer(0) : nullptr);
  }
  vtkBezierVolumeThreads::Run(0,
    [&]()
    {
      vtkSMPTools::For(0, latticeSize,
        [&](vtkIdType begin, vtkIdType end)
        {
          for (vtkIdType L = begin; L < end; ++L)
          {
            const vtkIdType id = newId[static_cast<size_t>(L)];
            if (id < 0)
              continue;
            const double* v = &lattice[static_cast<size_t>(L) * nc];
            std::copy_n(v, 3, pts + 3 * id);
            int ch = 3;
            for (size_t a = 0; a < width.size(); ++a)
            {
              for (int c = 0; c < width[a]; ++c, ++ch)
              {
                if (dOut[a])
                  dOut[a][id * width[a] + c] = v[ch];
                else
                  fOut[a][id * width[a] + c] = static_cast<float>(v[ch]);
              }
            }
          }
        });
    });
  lattice.clear();
  lattice.shrink_to_fit();

  // Cells, their degrees and the copied cell data.
  vtkIdType nCells = 0;
  for (int ck = 0; ck < cellDims[2]; ++ck)
    for (int cj = 0; cj < cellDims[1]; ++cj)
      for (int ci = 0; ci < cellDims[0]; ++ci)
        nCells += nodes.IsCellEmitted(ci, cj, ck) ? 1 : 0;
  vtkNew<vtkIdTypeArray> offsets;
  offsets->SetNumberOfValues(nCells + 1);
  vtkNew<vtkIdTypeArray> connectivity;
  connectivity->SetNumberOfValues(nCells * npc);
  std::vector<vtkIdType> sourceCell(static_cast<size_t>(nCells));
  vtkIdType cell = 0;
  for (int ck = 0; ck < cellDims[2]; ++ck)
    for (int cj = 0; cj < cellDims[1]; ++cj)
      for (int ci = 0; ci < cellDims[0]; ++ci)
      {
        if (!nodes.IsCellEmitted(ci, cj, ck))
          continue;
        offsets->SetValue(cell, cell * npc);
        vtkIdType* conn = connectivity->GetPointer(cell * npc);
        for (int c = 0; c <= order; ++c)
          for (int b = 0; b <= order; ++b)
            for (int a = 0; a <= order; ++a)
            {
              const vtkIdType L = (order * ci + a) +
                static_cast<vtkIdType>(lat[0]) *
                  ((order * cj + b) + static_cast<vtkIdType>(lat[1]) * (order * ck + c));
              conn[vtkOrder[a + (order + 1) * (b + (order + 1) * c)]] =
                newId[static_cast<size_t>(L)];
            }
        sourceCell[static_cast<size_t>(cell)] = nodes.GetInputCellId(ci, cj, ck);
        ++cell;
      }
  offsets->SetValue(nCells, nCells * npc);
  vtkNew<vtkCellArray> cells;
  cells->SetData(offsets, connectivity);

  output->SetPoints(points);
  output->SetCells(degree == 3 ? VTK_BEZIER_HEXAHEDRON : VTK_HEXAHEDRON, cells);
  vtkPointData* outPD = output->GetPointData();
  for (size_t a = 0; a < outArrays.size(); ++a)
  {
    outPD->AddArray(outArrays[a]);
    if (arrays[a] == inPD->GetScalars())
      outPD->SetActiveScalars(outArrays[a]->GetName());
    if (arrays[a] == inPD->GetVectors())
      outPD->SetActiveVectors(outArrays[a]->GetName());
  }

  vtkCellData* inCD = input->GetCellData();
  vtkCellData* outCD = output->GetCellData();
  // Ghost cells are not emitted, so the ghost array is not copied (must precede CopyAllocate).
  outCD->CopyFieldOff(vtkDataSetAttributes::GhostArrayName());
  outCD->CopyAllocate(inCD, nCells);
  for (vtkIdType c = 0; c < nCells; ++c)
  {
    outCD->CopyData(inCD, sourceCell[static_cast<size_t>(c)], c);
  }
  if (degree == 3)
  {
    vtkNew<vtkIdTypeArray> degrees;
    degrees->SetName("HigherOrderDegrees");
    degrees->SetNumberOfComponents(3);
    degrees->SetNumberOfTuples(nCells);
    degrees->FillValue(3);
    outCD->SetHigherOrderDegrees(degrees);
  }
  this->UpdateProgress(1.0);
  return 1;
}

//------------------------------------------------------------------------------
void vtkStructuredGridToBezierHexahedra::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Tension: " << this->Tension << "\n";
  os << indent << "Degree: " << this->Degree << "\n";
  os << indent << "UseMonotoneLimiter: " << (this->UseMonotoneLimiter ? "On" : "Off") << "\n";
  os << indent << "PointDataArraySelection:\n";
  this->PointDataArraySelection->PrintSelf(os, indent.GetNextIndent());
  os << indent << "NumberOfSkippedCells: " << this->NumberOfSkippedCells << "\n";
  os << indent << "NumberOfInvertedCells: " << this->NumberOfInvertedCells << "\n";
}
