// SPDX-License-Identifier: BSD-3-Clause
// The paper's three-quarter torus, tricubic, Physical opacity, perspective camera, with an
// opaque sphere partly inside the volume: the volume is depth-tested against it.
#include "vtkActor.h"
#include "vtkBezierVolumeMapper.h"
#include "vtkBezierVolumeSource.h"
#include "vtkCamera.h"
#include "vtkDataArray.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPolyDataMapper.h"
#include "vtkProperty.h"
#include "vtkRegressionTestImage.h"
#include "vtkRenderWindow.h"
#include "vtkRenderWindowInteractor.h"
#include "vtkRenderer.h"
#include "vtkSphereSource.h"
#include "vtkStructuredGrid.h"
#include "vtkVolume.h"

#include "bvMapperTestUtilities.h"

#include <iostream>

int TestBezierVolumeMapperSphere(int argc, char* argv[])
{
  vtkNew<vtkBezierVolumeSource> source;
  source->Update();
  double range[2];
  source->GetOutput()->GetPointData()->GetScalars()->GetRange(range);

  vtkNew<vtkBezierVolumeMapper> mapper;
  mapper->SetInputConnection(source->GetOutputPort());
  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  volume->SetProperty(HueRampProperty(range[0], range[1], 0.9, 0.5));

  // An opaque sphere through the volume's first quarter.
  vtkNew<vtkSphereSource> sphere;
  sphere->SetCenter(2.0, 0.0, 0.0);
  sphere->SetRadius(0.45);
  sphere->SetThetaResolution(48);
  sphere->SetPhiResolution(48);
  vtkNew<vtkPolyDataMapper> sphereMapper;
  sphereMapper->SetInputConnection(sphere->GetOutputPort());
  vtkNew<vtkActor> actor;
  actor->SetMapper(sphereMapper);
  actor->GetProperty()->SetColor(0.9, 0.9, 0.9);

  vtkNew<vtkRenderer> ren;
  ren->SetBackground(0.1, 0.1, 0.15);
  ren->AddActor(actor);
  ren->AddVolume(volume);
  vtkNew<vtkRenderWindow> win;
  win->SetMultiSamples(0);
  win->SetSize(300, 300);
  win->AddRenderer(ren);
  vtkNew<vtkRenderWindowInteractor> iren;
  iren->SetRenderWindow(win);

  vtkCamera* cam = ren->GetActiveCamera();
  cam->SetPosition(3.5, -5.0, 4.5);
  cam->SetFocalPoint(0.0, 0.0, 0.0);
  cam->SetViewUp(0.0, 0.0, 1.0);
  ren->ResetCamera();
  win->Render();

  int failures = 0;
  if (mapper->GetNumberOfCellsRendered() != 3 || mapper->GetNumberOfSegmentsComposited() == 0)
  {
    std::cerr << "expected the 3 torus cells rendered, got " << mapper->GetNumberOfCellsRendered()
              << " and " << mapper->GetNumberOfSegmentsComposited() << " segments\n";
    ++failures;
  }
  const int retVal = vtkRegressionTestImage(win);
  // Interactive renders: a tiny allocated render time coarsens the image sample distance
  // (AutoAdjustSampleDistances, on by default), a still render restores full resolution.
  win->SetDesiredUpdateRate(1000.0);
  win->Render();
  win->Render();
  const float interactive = mapper->GetImageSampleDistance();
  win->SetDesiredUpdateRate(0.0001);
  win->Render();
  win->Render();
  if (!(interactive > 1.5f) || mapper->GetImageSampleDistance() != 1.0f)
  {
    std::cerr << "AutoAdjustSampleDistances: interactive " << interactive << ", still "
              << mapper->GetImageSampleDistance() << "\n";
    ++failures;
  }
  if (retVal == vtkRegressionTester::DO_INTERACTOR)
  {
    iren->Start();
  }
  return failures == 0 && retVal != vtkRegressionTester::FAILED ? EXIT_SUCCESS : EXIT_FAILURE;
}
