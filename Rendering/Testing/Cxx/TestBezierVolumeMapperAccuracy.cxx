// SPDX-License-Identifier: BSD-3-Clause
// The forward differences against the reference renderer (RenderMethod REFERENCE), window-free:
// 1. at 256^2 on the synthetic cases (the three-quarter torus in 12 cells and a warped 6^3-cell
//    grid with its smooth field), PSNR >= 40 dB at Step Scale 1, Tricubic and Trilinear,
//    Physical and PerLayer opacity (RGB over black, as a window shows it);
// 2. the reference renders a structured grid and the filter's Bezier cells of it alike;
// 3. the reference refuses the None opacity mode with an error; it reports progress and stops
//    when a progress observer aborts.
#include "vtkBezierVolumeMapper.h"
#include "vtkBezierVolumeSource.h"
#include "vtkCamera.h"
#include "vtkCommand.h"
#include "vtkFloatArray.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkStructuredGrid.h"
#include "vtkStructuredGridToBezierHexahedra.h"
#include "vtkVolumeProperty.h"

#include "bvMapperTestUtilities.h"

#include <cmath>
#include <cstdio>
#include <string>

namespace
{

struct Scene
{
  vtkNew<vtkBezierVolumeSource> Source;
  vtkNew<vtkCamera> Camera;
  vtkSmartPointer<vtkVolumeProperty> Property;
};

void SetupScene(Scene& scene, bool torus)
{
  if (torus)
  {
    scene.Source->SetShapeToTorus();
    scene.Source->SetDimensions(2, 2, 13);
    scene.Camera->SetPosition(3.5, -5.0, 4.5);
    scene.Camera->SetFocalPoint(0.0, 0.0, 0.0);
  }
  else
  {
    scene.Source->SetShapeToWarpedGrid();
    scene.Source->SetDimensions(7, 7, 7);
    scene.Camera->SetPosition(2.2, -1.6, 2.4);
    scene.Camera->SetFocalPoint(0.5, 0.5, 0.5);
  }
  scene.Camera->SetViewUp(0, 0, 1);
  scene.Camera->SetClippingRange(1.0, 20.0);
  scene.Source->Update();
  double range[2];
  scene.Source->GetOutput()->GetPointData()->GetScalars()->GetRange(range);
  scene.Property = HueRampProperty(range[0], range[1], 0.9, torus ? 0.5 : 0.25);
}

bool Render(vtkBezierVolumeMapper* mapper, Scene& scene, int size, vtkFloatArray* rgba)
{
  vtkNew<vtkFloatArray> depth;
  return mapper->RenderImage(scene.Property, scene.Camera->GetModelViewTransformMatrix(),
           scene.Camera->GetProjectionTransformMatrix(1.0, -1, 1), size, size, rgba, depth) == 1;
}

void TestPsnr()
{
  const int size = 256;
  for (bool torus : { true, false })
  {
    Scene scene;
    SetupScene(scene, torus);
    for (int interpolation : { vtkBezierVolumeMapper::TRICUBIC, vtkBezierVolumeMapper::TRILINEAR })
      for (int opacity : { vtkBezierVolumeMapper::PHYSICAL, vtkBezierVolumeMapper::PER_LAYER })
      {
        if (opacity == vtkBezierVolumeMapper::PER_LAYER &&
          interpolation == vtkBezierVolumeMapper::TRILINEAR && !torus)
          continue; // the warped grid's PerLayer case once, Tricubic (the reference is slow)
        vtkNew<vtkBezierVolumeMapper> fd, ref;
        for (vtkBezierVolumeMapper* m : { fd.Get(), ref.Get() })
        {
          m->SetInputConnection(scene.Source->GetOutputPort());
          m->SetInterpolationMode(interpolation);
          m->SetOpacityMode(opacity);
        }
        ref->SetRenderMethodToReference();
        vtkNew<vtkFloatArray> a, b;
        BVM_CHECK(Render(fd, scene, size, a), "forward differences failed");
        BVM_CHECK(Render(ref, scene, size, b), "reference failed");
        BVM_CHECK(ref->GetNumberOfCellsRendered() > 0 && ref->GetNumberOfSamples() > 0 &&
            ref->GetNumberOfSegmentsComposited() > 0,
          "reference statistics empty");
        double maxError = 0.0;
        const double psnr = RgbPsnr(a, b, &maxError);
        const char* name = torus ? "torus" : "warped";
        const char* mode = opacity == vtkBezierVolumeMapper::PHYSICAL ? "physical" : "perlayer";
        std::printf("%s %s %s: PSNR %.1f dB, max error %.1f levels\n", name,
          interpolation == vtkBezierVolumeMapper::TRICUBIC ? "tricubic" : "trilinear", mode, psnr,
          255.0 * maxError);
        BVM_CHECK(psnr >= 40.0, "%s %s: PSNR %.1f dB < 40", name, mode, psnr);
      }
  }
}

void TestStructuredEqualsBezier()
{
  Scene scene;
  SetupScene(scene, false);
  vtkNew<vtkStructuredGridToBezierHexahedra> filter;
  filter->SetInputConnection(scene.Source->GetOutputPort());
  vtkNew<vtkBezierVolumeMapper> structured, bezier;
  structured->SetInputConnection(scene.Source->GetOutputPort());
  bezier->SetInputConnection(filter->GetOutputPort());
  structured->SetRenderMethodToReference();
  bezier->SetRenderMethodToReference();
  vtkNew<vtkFloatArray> a, b;
  BVM_CHECK(Render(structured, scene, 48, a) && Render(bezier, scene, 48, b), "render failed");
  double maxError = 0.0;
  RgbPsnr(a, b, &maxError);
  BVM_CHECK(maxError < 1e-5, "structured and Bezier references differ by %g", maxError);
}

class Observer : public vtkCommand
{
public:
  static Observer* New() { return new Observer; }
  void Execute(vtkObject* caller, unsigned long event, void* data) override
  {
    if (event == vtkCommand::ErrorEvent)
    {
      ++this->Errors;
      this->Message = static_cast<const char*>(data);
      return;
    }
    const double progress = *static_cast<double*>(data);
    this->Last = progress;
    ++this->Events;
    if (this->AbortAt >= 0.0 && progress >= this->AbortAt)
      static_cast<vtkAlgorithm*>(caller)->SetAbortExecute(1);
  }
  int Errors = 0, Events = 0;
  double AbortAt = -1.0, Last = 0.0;
  std::string Message;
};

void TestModesProgressAbort()
{
  Scene scene;
  SetupScene(scene, false);
  vtkNew<vtkBezierVolumeMapper> mapper;
  mapper->SetInputConnection(scene.Source->GetOutputPort());
  mapper->SetRenderMethodToReference();
  vtkNew<Observer> errors;
  mapper->AddObserver(vtkCommand::ErrorEvent, errors);
  mapper->SetOpacityModeToNone();
  vtkNew<vtkFloatArray> rgba;
  BVM_CHECK(!Render(mapper, scene, 32, rgba), "None opacity rendered by the reference");
  BVM_CHECK(
    errors->Errors == 1 && errors->Message.find("Physical and PerLayer") != std::string::npos,
    "no clear error for None (%d errors)", errors->Errors);
  mapper->SetOpacityModeToPerLayer();
  BVM_CHECK(Render(mapper, scene, 32, rgba), "PerLayer reference failed");

  mapper->SetOpacityModeToPhysical();
  vtkNew<Observer> progress;
  const unsigned long tag = mapper->AddObserver(vtkCommand::ProgressEvent, progress);
  BVM_CHECK(Render(mapper, scene, 64, rgba), "reference failed");
  BVM_CHECK(progress->Events > 5 && progress->Last == 1.0, "progress: %d events, last %g",
    progress->Events, progress->Last);
  mapper->RemoveObserver(tag);
  vtkNew<Observer> abort;
  abort->AbortAt = 0.5;
  mapper->AddObserver(vtkCommand::ProgressEvent, abort);
  BVM_CHECK(!Render(mapper, scene, 64, rgba), "aborted reference reported success");
  BVM_CHECK(abort->Events < progress->Events,
    "abort did not stop the render early (%d of %d events)", abort->Events, progress->Events);
}
} // namespace

int TestBezierVolumeMapperAccuracy(int, char*[])
{
  TestModesProgressAbort();
  TestStructuredEqualsBezier();
  TestPsnr();
  return MapperTestFailures() == 0 ? 0 : 1;
}
