"""BezierVolume: analytic volume rendering of curvilinear grids (Bethel 1993) for VTK/ParaView.

Every wrapped class of the project's VTK modules, BezierVolume::Filters and
BezierVolume::Rendering:

    from bezier_volume import vtkStructuredGridToBezierHexahedra, vtkBezierVolumeSource
    from bezier_volume import vtkBezierVolumeMapper
"""
from .vtkBezierVolumeFilters import *  # noqa: F401,F403
from .vtkBezierVolumeRendering import *  # noqa: F401,F403
