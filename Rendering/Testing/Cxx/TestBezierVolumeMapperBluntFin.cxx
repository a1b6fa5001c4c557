// SPDX-License-Identifier: BSD-3-Clause
// The NASA blunt fin (../shared/data; skipped when absent) rendered directly from the PLOT3D
// structured grid, tricubic, with the paper's hue ramp and a linear opacity ramp; parallel
// camera.
#include "vtkBezierVolumeMapper.h"
#include "vtkCamera.h"
#include "vtkDataArray.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkMultiBlockPLOT3DReader.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkRegressionTestImage.h"
#include "vtkRenderWindow.h"
#include "vtkRenderWindowInteractor.h"
#include "vtkRenderer.h"
#include "vtkStructuredGrid.h"
#include "vtkVolume.h"
#include <vtksys/SystemTools.hxx>

#include "bvMapperTestUtilities.h"

#include <iostream>
#include <string>

int TestBezierVolumeMapperBluntFin(int argc, char* argv[])
{
  const std::string dir = BEZIERVOLUME_DATA_DIR;
  const std::string xyz = dir + "/bluntfinxyz.bin", q = dir + "/bluntfinq.bin";
  if (!vtksys::SystemTools::FileExists(xyz) || !vtksys::SystemTools::FileExists(q))
  {
    std::cout << "SKIP: " << xyz << " not found (../shared/data is absent)\n";
    return 125;
  }
  vtkNew<vtkMultiBlockPLOT3DReader> reader;
  reader->SetXYZFileName(xyz.c_str());
  reader->SetQFileName(q.c_str());
  reader->SetScalarFunctionNumber(100);
  reader->Update();
  auto* grid = vtkStructuredGrid::SafeDownCast(reader->GetOutput()->GetBlock(0));
  if (!grid)
  {
    std::cerr << "no structured grid in the blunt fin\n";
    return EXIT_FAILURE;
  }
  double range[2], bounds[6];
  grid->GetPointData()->GetScalars()->GetRange(range);
  grid->GetBounds(bounds);
  const double diagonal = std::sqrt((bounds[1] - bounds[0]) * (bounds[1] - bounds[0]) +
    (bounds[3] - bounds[2]) * (bounds[3] - bounds[2]) +
    (bounds[5] - bounds[4]) * (bounds[5] - bounds[4]));

  vtkNew<vtkBezierVolumeMapper> mapper;
  mapper->SetInputData(grid);
  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  volume->SetProperty(HueRampProperty(range[0], range[1], 0.5, diagonal / 20.0));

  vtkNew<vtkRenderer> ren;
  ren->SetBackground(0.0, 0.0, 0.0);
  ren->AddVolume(volume);
  vtkNew<vtkRenderWindow> win;
  win->SetMultiSamples(0);
  win->SetSize(320, 240);
  win->AddRenderer(ren);
  vtkNew<vtkRenderWindowInteractor> iren;
  iren->SetRenderWindow(win);
  vtkCamera* cam = ren->GetActiveCamera();
  cam->SetPosition(-1.0, -0.6, 0.8);
  cam->SetFocalPoint(0.0, 0.0, 0.0);
  cam->SetViewUp(0.0, 0.0, 1.0);
  cam->ParallelProjectionOn();
  ren->ResetCamera();
  cam->Zoom(1.3);
  win->Render();
  std::cout << "blunt fin: " << mapper->GetNumberOfCellsRendered() << " cells ("
            << mapper->GetNumberOfCellsCulled() << " culled), "
            << mapper->GetNumberOfSegmentsComposited() << " segments, "
            << mapper->GetNumberOfCellsInCycles() << " in visibility cycles, "
            << mapper->GetSetupTime() + mapper->GetSortTime() + mapper->GetCompositeTime()
            << " ms\n";
  int failures = 0;
  // Every cell is valid and on screen: each is rendered or culled (at 320 x 240 a fifth of
  // them hold no pixel centre), none skipped.
  if (mapper->GetNumberOfCellsRendered() < 25000 || mapper->GetNumberOfCellsSkipped() != 0 ||
    mapper->GetNumberOfCellsRendered() + mapper->GetNumberOfCellsCulled() != 37479)
  {
    std::cerr << "expected the 37479 cells rendered or culled, most rendered: "
              << mapper->GetNumberOfCellsRendered() << " rendered, "
              << mapper->GetNumberOfCellsCulled() << " culled, "
              << mapper->GetNumberOfCellsSkipped() << " skipped\n";
    ++failures;
  }
  const int retVal = vtkRegressionTestImage(win);
  if (retVal == vtkRegressionTester::DO_INTERACTOR)
  {
    iren->Start();
  }
  return failures == 0 && retVal != vtkRegressionTester::FAILED ? EXIT_SUCCESS : EXIT_FAILURE;
}
