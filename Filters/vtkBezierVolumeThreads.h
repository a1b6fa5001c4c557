// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkBezierVolumeThreads
 * @brief   Runs vtkSMPTools work on threads even where the process default is Sequential.
 *
 * Debian's ParaView 5.11 builds vtkSMPTools with the Sequential backend as its default. Changing
 * the global backend would change every other filter's behaviour, so BezierVolume's own loops run
 * inside vtkSMPTools::LocalScope with the STDThread backend instead (when the build has it), and
 * leave the process-wide setting untouched. With any other default backend (TBB, OpenMP, or
 * STDThread chosen by VTK_SMP_BACKEND_IN_USE) that backend is used as it is.
 */
#ifndef vtkBezierVolumeThreads_h
#define vtkBezierVolumeThreads_h

#include "vtkSMPTools.h"

#include <string>
#include <utility>

class vtkBezierVolumeThreads
{
public:
  /**
   * Calls f() in a scope where vtkSMPTools::For runs on up to maxThreads threads (0: all cores).
   */
  template <typename F>
  static void Run(int maxThreads, F&& f)
  {
    const std::string backend = vtkSMPTools::GetBackend();
    if (backend == "Sequential")
    {
      vtkSMPTools::LocalScope(vtkSMPTools::Config{ maxThreads, "STDThread", false }, f);
    }
    else if (maxThreads > 0)
    {
      vtkSMPTools::LocalScope(vtkSMPTools::Config{ maxThreads }, f);
    }
    else
    {
      std::forward<F>(f)();
    }
  }
};

#endif
