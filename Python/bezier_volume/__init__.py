"""BezierVolume: analytic volume rendering of curvilinear grids (Bethel 1993) for VTK/ParaView.

Every wrapped class of the two VTK modules, BezierVolume::Filters and BezierVolume::Rendering:

    from bezier_volume import vtkBezierVolumeMapper, vtkStructuredGridToBezierHexahedra
"""
from .vtkBezierVolumeFilters import *  # noqa: F401,F403
# from .vtkBezierVolumeRendering import *  # noqa: F401,F403
