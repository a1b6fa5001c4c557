// SPDX-License-Identifier: BSD-3-Clause
#include "vtkBezierVolumeRepresentation.h"

#include "vtkBezierVolumeMapper.h"

#include "vtkAlgorithmOutput.h"
#include "vtkBoundingBox.h"
#include "vtkCallbackCommand.h"
#include "vtkCellData.h"
#include "vtkColorTransferFunction.h"
#include "vtkCommand.h"
#include "vtkCompositeDataIterator.h"
#include "vtkCompositeDataSet.h"
#include "vtkDataSetAttributes.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMath.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPVLODVolume.h"
#include "vtkPVRenderView.h"
#include "vtkRenderer.h"
#include "vtkScalarsToColors.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkStructuredGrid.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolumeProperty.h"

#include <algorithm>

vtkStandardNewMacro(vtkBezierVolumeRepresentation);

namespace
{
// Adds the bounds of the cells of ds that are not ghosts (what this piece draws) to box.
void AddOwnedBounds(vtkDataSet* ds, vtkBoundingBox& box)
{
  vtkUnsignedCharArray* ghosts = ds->GetCellData()->GetGhostArray();
  if (!ghosts)
  {
    if (ds->GetNumberOfCells() > 0)
    {
      box.AddBounds(ds->GetBounds());
    }
    return;
  }
  double b[6];
  for (vtkIdType c = 0; c < ds->GetNumberOfCells(); ++c)
  {
    if (ghosts->GetValue(c) &
      (vtkDataSetAttributes::DUPLICATECELL | vtkDataSetAttributes::HIDDENCELL))
    {
      continue;
    }
    ds->GetCellBounds(c, b);
    box.AddBounds(b);
  }
}

// Cells of a dataset or of all the leaves of a composite dataset.
vtkIdType CellCount(vtkDataObject* data)
{
  if (auto ds = vtkDataSet::SafeDownCast(data))
  {
    return ds->GetNumberOfCells();
  }
  auto cds = vtkCompositeDataSet::SafeDownCast(data);
  return cds ? cds->GetNumberOfCells() : 0;
}

void ForwardProgress(vtkObject*, unsigned long, void* clientData, void* callData)
{
  auto* self = static_cast<vtkBezierVolumeRepresentation*>(clientData);
  self->UpdateProgress(*static_cast<double*>(callData));
}
} // namespace

//------------------------------------------------------------------------------
vtkBezierVolumeRepresentation::vtkBezierVolumeRepresentation()
{
  this->Mapper = vtkSmartPointer<vtkBezierVolumeMapper>::New();
  // ParaView decides still and interactive quality itself (LOD); no time-based adaptation.
  this->Mapper->AutoAdjustSampleDistancesOff();
  vtkNew<vtkCallbackCommand> progress;
  progress->SetCallback(ForwardProgress);
  progress->SetClientData(this);
  this->Mapper->AddObserver(vtkCommand::ProgressEvent, progress);
  this->Actor->SetEnableLOD(0);
  this->SetProgressText("Rendering Bezier Volume");
}

//------------------------------------------------------------------------------
vtkBezierVolumeRepresentation::~vtkBezierVolumeRepresentation() = default;

//------------------------------------------------------------------------------
vtkBezierVolumeMapper* vtkBezierVolumeRepresentation::GetMapper()
{
  return this->Mapper;
}

//------------------------------------------------------------------------------
int vtkBezierVolumeRepresentation::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkStructuredGrid");
  info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkUnstructuredGrid");
  info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkCompositeDataSet");
  info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
  return 1;
}

//------------------------------------------------------------------------------
int vtkBezierVolumeRepresentation::RequestUpdateExtent(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  if (!this->Superclass::RequestUpdateExtent(request, inputVector, outputVector))
  {
    return 0;
  }
  // One ghost level: Catmull-Rom tangents at a piece's boundary need the neighbour's nodes.
  for (int i = 0; i < inputVector[0]->GetNumberOfInformationObjects(); ++i)
  {
    vtkInformation* info = inputVector[0]->GetInformationObject(i);
    const int ghosts = info->Has(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_GHOST_LEVELS())
      ? info->Get(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_GHOST_LEVELS())
      : 0;
    info->Set(
      vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_GHOST_LEVELS(), std::max(ghosts, 1));
  }
  return 1;
}

//------------------------------------------------------------------------------
int vtkBezierVolumeRepresentation::RequestData(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkMath::UninitializeBounds(this->DataBounds);
  this->DataSize = 0;
  // What this piece renders: a dataset, or a composite dataset with at least one block the
  // mapper takes (all its blocks are rendered together, in one visibility order).
  vtkDataObject* renderable = nullptr;
  vtkMTimeType time = 0;
  if (inputVector[0]->GetNumberOfInformationObjects() == 1)
  {
    vtkDataObject* input = vtkDataObject::GetData(inputVector[0], 0);
    if (auto cds = vtkCompositeDataSet::SafeDownCast(input))
    {
      time = cds->GetMTime();
      vtkSmartPointer<vtkCompositeDataIterator> it;
      it.TakeReference(cds->NewIterator());
      for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
      {
        auto ds = vtkDataSet::SafeDownCast(it->GetCurrentDataObject());
        if (ds && ds->GetNumberOfCells() > 0 &&
          (vtkStructuredGrid::SafeDownCast(ds) || vtkUnstructuredGrid::SafeDownCast(ds)))
        {
          renderable = cds;
          time = std::max(time, ds->GetMTime());
        }
      }
    }
    else if ((renderable = vtkDataSet::SafeDownCast(input)))
    {
      time = renderable->GetMTime();
    }
  }
  // The piece handed to the view changes only when the data does (ranks without data keep one
  // empty piece): the view's ordered-compositing set-up runs collectives only when some piece
  // changed, so the ranks must agree on that.
  if (renderable)
  {
    if (renderable != this->CachedInput || time != this->CachedInputTime || !this->Cache ||
      !this->Cache->IsA(renderable->GetClassName()))
    {
      this->Cache.TakeReference(renderable->NewInstance());
      this->Cache->ShallowCopy(renderable);
      this->CachedInput = renderable;
      this->CachedInputTime = time;
    }
    // Bounds of what this piece draws: its cells that are not ghosts, in every block.
    vtkBoundingBox owned;
    if (auto cds = vtkCompositeDataSet::SafeDownCast(this->Cache))
    {
      vtkSmartPointer<vtkCompositeDataIterator> it;
      it.TakeReference(cds->NewIterator());
      for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
      {
        if (auto ds = vtkDataSet::SafeDownCast(it->GetCurrentDataObject()))
        {
          AddOwnedBounds(ds, owned);
        }
      }
    }
    else
    {
      AddOwnedBounds(vtkDataSet::SafeDownCast(this->Cache), owned);
    }
    if (owned.IsValid())
    {
      owned.GetBounds(this->DataBounds);
    }
    this->DataSize = this->Cache->GetActualMemorySize();
  }
  else if (!this->Cache || CellCount(this->Cache) > 0 || this->CachedInput)
  {
    // Ranks without data still take part in the view's collective data delivery and ordered
    // compositing: give them an empty piece, never none.
    this->Cache = vtkSmartPointer<vtkUnstructuredGrid>::New();
    this->CachedInput = nullptr;
    this->CachedInputTime = 0;
  }
  return this->Superclass::RequestData(request, inputVector, outputVector);
}

//------------------------------------------------------------------------------
int vtkBezierVolumeRepresentation::ProcessViewRequest(
  vtkInformationRequestKey* request_type, vtkInformation* inInfo, vtkInformation* outInfo)
{
  if (!this->Superclass::ProcessViewRequest(request_type, inInfo, outInfo))
  {
    return 0;
  }
  if (request_type == vtkPVView::REQUEST_UPDATE())
  {
    vtkPVRenderView::SetPiece(inInfo, this, this->Cache, this->DataSize);
    // The volumetric data is rendered where it is; never delivered to the client.
    vtkPVRenderView::SetDeliverToClientAndRenderingProcesses(inInfo, this, false, false);
    outInfo->Set(vtkPVRenderView::NEED_ORDERED_COMPOSITING(), 1);
    vtkNew<vtkMatrix4x4> matrix;
    this->Actor->GetMatrix(matrix);
    vtkPVRenderView::SetGeometryBounds(inInfo, this, this->DataBounds, matrix);
    vtkPVRenderView::SetRequiresDistributedRendering(inInfo, this, true);
    vtkPVRenderView::SetOrderedCompositingConfiguration(
      inInfo, this, vtkPVRenderView::USE_BOUNDS_FOR_REDISTRIBUTION, this->DataBounds);
  }
  else if (request_type == vtkPVView::REQUEST_UPDATE_LOD())
  {
    vtkPVRenderView::SetRequiresDistributedRenderingLOD(inInfo, this, true);
  }
  else if (request_type == vtkPVView::REQUEST_RENDER())
  {
    vtkAlgorithmOutput* producer = vtkPVRenderView::GetPieceProducer(inInfo, this);
    vtkDataObject* data = producer ? producer->GetProducer()->GetOutputDataObject(0) : nullptr;
    if (data && CellCount(data) > 0)
    {
      this->Mapper->SetInputConnection(producer);
      this->UpdateMapperParameters(inInfo->Has(vtkPVRenderView::USE_LOD()) != 0);
      this->Actor->SetMapper(this->Mapper);
    }
    else
    {
      this->Actor->SetMapper(nullptr);
    }
  }
  return 1;
}

//------------------------------------------------------------------------------
void vtkBezierVolumeRepresentation::UpdateMapperParameters(bool lod)
{
  vtkInformation* info = this->GetInputArrayInformation(0);
  const char* name = nullptr;
  if (info && info->Has(vtkDataObject::FIELD_NAME()))
  {
    name = info->Get(vtkDataObject::FIELD_NAME());
  }
  this->Mapper->SelectScalarArray(name);
  this->Mapper->SetScalarMode(VTK_SCALAR_MODE_USE_POINT_FIELD_DATA);
  if (vtkColorTransferFunction* ctf = this->Property->GetRGBTransferFunction(0))
  {
    this->Mapper->SetVectorMode(ctf->GetVectorMode() == vtkScalarsToColors::COMPONENT
        ? vtkBezierVolumeMapper::COMPONENT
        : vtkBezierVolumeMapper::MAGNITUDE);
    this->Mapper->SetVectorComponent(ctf->GetVectorComponent());
  }
  this->Property->SetIndependentComponents(true);
  this->Mapper->SetImageSampleDistance(
    static_cast<float>(lod ? this->LODImageSampleDistance : this->ImageSampleDistance));
}

//------------------------------------------------------------------------------
bool vtkBezierVolumeRepresentation::AddToView(vtkView* view)
{
  if (auto rview = vtkPVRenderView::SafeDownCast(view))
  {
    rview->GetRenderer()->AddActor(this->Actor);
    return this->Superclass::AddToView(view);
  }
  return false;
}

//------------------------------------------------------------------------------
bool vtkBezierVolumeRepresentation::RemoveFromView(vtkView* view)
{
  if (auto rview = vtkPVRenderView::SafeDownCast(view))
  {
    rview->GetRenderer()->RemoveActor(this->Actor);
    return this->Superclass::RemoveFromView(view);
  }
  return false;
}

//------------------------------------------------------------------------------
void vtkBezierVolumeRepresentation::SetInterpolationMode(int mode)
{
  this->Mapper->SetInterpolationMode(mode);
}
void vtkBezierVolumeRepresentation::SetTension(double beta)
{
  this->Mapper->SetTension(beta);
}
void vtkBezierVolumeRepresentation::SetUseMonotoneLimiter(int on)
{
  this->Mapper->SetUseMonotoneLimiter(on);
}
void vtkBezierVolumeRepresentation::SetStepScale(double scale)
{
  this->Mapper->SetStepScale(scale);
}
void vtkBezierVolumeRepresentation::SetOpacityMode(int mode)
{
  this->Mapper->SetOpacityMode(mode);
}
void vtkBezierVolumeRepresentation::SetUseThicknessCorrection(int on)
{
  this->Mapper->SetUseThicknessCorrection(on);
}
void vtkBezierVolumeRepresentation::SetGamma(double gamma)
{
  this->Mapper->SetGamma(gamma);
}
void vtkBezierVolumeRepresentation::SetSortMode(int mode)
{
  this->Mapper->SetSortMode(mode);
}
void vtkBezierVolumeRepresentation::SetNumberOfThreads(int n)
{
  this->Mapper->SetNumberOfThreads(n);
}

//------------------------------------------------------------------------------
void vtkBezierVolumeRepresentation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "ImageSampleDistance: " << this->ImageSampleDistance << "\n";
  os << indent << "LODImageSampleDistance: " << this->LODImageSampleDistance << "\n";
  os << indent << "Mapper:\n";
  this->Mapper->PrintSelf(os, indent.GetNextIndent());
}
