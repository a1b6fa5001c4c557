// SPDX-License-Identifier: BSD-3-Clause
// The three-quarter torus in six viewports of one window: rows trilinear (bottom) and tricubic
// (top), columns Physical, PerLayer (eq. 8) and None opacity; parallel camera.
#include "vtkBezierVolumeMapper.h"
#include "vtkBezierVolumeSource.h"
#include "vtkCamera.h"
#include "vtkDataArray.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkRegressionTestImage.h"
#include "vtkRenderWindow.h"
#include "vtkRenderWindowInteractor.h"
#include "vtkRenderer.h"
#include "vtkStructuredGrid.h"
#include "vtkVolume.h"

#include "bvMapperTestUtilities.h"

#include <iostream>

int TestBezierVolumeMapperModes(int argc, char* argv[])
{
  vtkNew<vtkBezierVolumeSource> source;
  source->Update();
  double range[2];
  source->GetOutput()->GetPointData()->GetScalars()->GetRange(range);
  auto property = HueRampProperty(range[0], range[1], 0.8, 0.4);

  vtkNew<vtkRenderWindow> win;
  win->SetMultiSamples(0);
  win->SetSize(450, 300);
  vtkNew<vtkRenderWindowInteractor> iren;
  iren->SetRenderWindow(win);
  vtkNew<vtkCamera> cam;
  cam->SetPosition(2.0, -6.0, 5.0);
  cam->SetFocalPoint(0.0, 0.0, 0.0);
  cam->SetViewUp(0.0, 0.0, 1.0);
  cam->ParallelProjectionOn();
  vtkNew<vtkBezierVolumeMapper> mappers[6];
  int failures = 0;
  for (int row = 0; row < 2; ++row)
    for (int col = 0; col < 3; ++col)
    {
      vtkBezierVolumeMapper* mapper = mappers[3 * row + col];
      mapper->SetInputConnection(source->GetOutputPort());
      mapper->SetInterpolationMode(
        row == 0 ? vtkBezierVolumeMapper::TRILINEAR : vtkBezierVolumeMapper::TRICUBIC);
      mapper->SetOpacityMode(col);
      vtkNew<vtkVolume> volume;
      volume->SetMapper(mapper);
      volume->SetProperty(property);
      vtkNew<vtkRenderer> ren;
      ren->SetViewport(col / 3.0, row / 2.0, (col + 1) / 3.0, (row + 1) / 2.0);
      ren->SetBackground(0.1, 0.1, 0.15);
      ren->AddVolume(volume);
      ren->SetActiveCamera(cam);
      win->AddRenderer(ren);
      if (row == 0 && col == 0)
      {
        ren->ResetCamera();
      }
    }
  win->Render();
  for (auto& mapper : mappers)
  {
    if (mapper->GetNumberOfCellsRendered() != 3)
    {
      std::cerr << "a viewport rendered " << mapper->GetNumberOfCellsRendered() << " cells\n";
      ++failures;
    }
  }
  const int retVal = vtkRegressionTestImage(win);
  if (retVal == vtkRegressionTester::DO_INTERACTOR)
  {
    iren->Start();
  }
  return failures == 0 && retVal != vtkRegressionTester::FAILED ? EXIT_SUCCESS : EXIT_FAILURE;
}
