<ServerManagerConfiguration>
  <ProxyGroup name="sources">
    <SourceProxy name="BezierVolumeSource" class="vtkBezierVolumeSource"
                 label="Bezier Volume Source">
      <Documentation
        long_help="Small synthetic curvilinear grids: the paper's three-quarter torus and a warped grid."
        short_help="Synthetic curvilinear test grids.">
        Built-in datasets of the BezierVolume plugin. Torus: a square cross-section swept 270
        degrees around the z axis (Bethel 1993, example 1; the default 2 x 2 x 4 nodes are its
        three voxels). Warped Grid: a unit cube with nodes displaced by smooth sines and a smooth
        scalar field (a Gaussian blob plus a linear ramp). Point arrays: Scalars, Velocity.
      </Documentation>
      <IntVectorProperty name="Shape" command="SetShape" number_of_elements="1"
                         default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Torus" />
          <Entry value="1" text="Warped Grid" />
        </EnumerationDomain>
        <Documentation>Which grid to generate.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Dimensions" command="SetDimensions" number_of_elements="3"
                         default_values="2 2 4">
        <IntRangeDomain name="range" min="2 2 2" max="1024 1024 1024" />
        <Documentation>Number of grid nodes along i, j and k (torus: radial, height,
        angular). For the warped grid try 17 17 17.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="WarpAmplitude" command="SetWarpAmplitude"
                            number_of_elements="1" default_values="0.12">
        <DoubleRangeDomain name="range" min="0" max="0.15" />
        <Documentation>Node displacement of the warped grid as a fraction of the cube's edge
        (0: uniform grid).</Documentation>
      </DoubleVectorProperty>
      <Hints>
        <ShowInMenu category="Bezier Volume" />
      </Hints>
    </SourceProxy>
  </ProxyGroup>

  <ProxyGroup name="filters">
    <SourceProxy name="StructuredGridToBezierHexahedra"
                 class="vtkStructuredGridToBezierHexahedra"
                 label="Structured Grid To Bezier Hexahedra">
      <Documentation
        long_help="Converts each cell of a curvilinear grid into a tricubic Bezier hexahedron (Catmull-Rom control points)."
        short_help="Curvilinear grid to tricubic Bezier hexahedra.">
        Each hexahedral cell of the structured grid becomes a cubic triparametric Bezier solid
        whose 64 control points come from the grid by the Catmull-Rom formulation with tension
        beta (Bethel 1993), so shape and data are C1 across cells. Control points are shared
        between neighbouring cells. Cells touching blanked, NaN or infinite points are skipped.
        Degree 1 emits trilinear hexahedra instead.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkStructuredGrid" />
        </DataTypeDomain>
        <InputArrayDomain name="point_arrays" attribute_type="point" optional="1" />
        <Documentation>A structured (curvilinear) grid, or a multiblock of them.</Documentation>
      </InputProperty>
      <DoubleVectorProperty name="Tension" command="SetTension" number_of_elements="1"
                            default_values="1.0">
        <DoubleRangeDomain name="range" min="0.0" max="2.0" />
        <Documentation>Catmull-Rom tension beta: tangents D_i = beta/2 (P_(i+1) - P_(i-1)).
        1 is plain Catmull-Rom; 0 gives zero tangents.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Degree" command="SetDegree" number_of_elements="1"
                         default_values="3">
        <EnumerationDomain name="enum">
          <Entry value="3" text="Tricubic (Bezier, 64 points)" />
          <Entry value="1" text="Trilinear (8 points)" />
        </EnumerationDomain>
        <Documentation>Tricubic Bezier hexahedra, or trilinear hexahedra on the grid's
        nodes.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="UseMonotoneLimiter" command="SetUseMonotoneLimiter"
                         number_of_elements="1" default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>Keep each data array inside the range of the neighbouring grid values,
        so the cubic data invents no extrema near shocks. Geometry is not
        limited.</Documentation>
      </IntVectorProperty>
      <StringVectorProperty name="PointDataArrays" label="Point Arrays"
                            command="GetPointDataArraySelection"
                            number_of_elements_per_command="1" repeat_command="1"
                            si_class="vtkSIDataArraySelectionProperty">
        <ArrayListDomain name="array_list" input_domain_name="point_arrays">
          <RequiredProperties>
            <Property name="Input" function="Input" />
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>The point arrays to convert (all by default). Arrays not selected are
        not passed on.</Documentation>
      </StringVectorProperty>
      <Hints>
        <ShowInMenu category="Bezier Volume" />
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
