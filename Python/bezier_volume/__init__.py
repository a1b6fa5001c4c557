"""BezierVolume: analytic volume rendering of curvilinear grids (Bethel 1993) for VTK/ParaView.

Every wrapped class of the project's VTK modules (BezierVolume::Filters; BezierVolume::Rendering
joins when the volume mapper lands):

    from bezier_volume import vtkStructuredGridToBezierHexahedra, vtkBezierVolumeSource
"""
from .vtkBezierVolumeFilters import *  # noqa: F401,F403
