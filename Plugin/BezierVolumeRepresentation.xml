<ServerManagerConfiguration>
  <ProxyGroup name="representations">
    <RepresentationProxy name="BezierVolumeRepresentation"
                         class="vtkBezierVolumeRepresentation"
                         processes="client|renderserver|dataserver">
      <Documentation short_help="Analytic volume rendering of curvilinear grids">
        Volume-renders a structured grid (each cell a tricubic Bezier solid from the grid by
        Catmull-Rom, or trilinear), or Bezier / linear hexahedra, by sorted 3-D forward
        differencing and front-to-back compositing (Bethel 1993).
      </Documentation>
      <InputProperty command="SetInputConnection" name="Input">
        <DataTypeDomain composite_data_supported="1" name="input_type">
          <DataType value="vtkStructuredGrid" />
          <DataType value="vtkUnstructuredGrid" />
        </DataTypeDomain>
        <InputArrayDomain name="input_array_any" />
        <InputArrayDomain attribute_type="point" name="input_point_array" optional="1" />
        <Documentation>Set the input to the representation.</Documentation>
      </InputProperty>
      <IntVectorProperty command="SetVisibility" default_values="1" name="Visibility"
                         number_of_elements="1">
        <BooleanDomain name="bool" />
        <Documentation>Set the visibility for this representation.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty command="SetForceUseCache" default_values="0" is_internal="1"
                         name="ForceUseCache" number_of_elements="1">
        <BooleanDomain name="bool" />
      </IntVectorProperty>
      <DoubleVectorProperty command="SetForcedCacheKey" default_values="none" is_internal="1"
                            name="ForcedCacheKey" number_of_elements="1">
        <DoubleRangeDomain name="range" />
      </DoubleVectorProperty>
      <StringVectorProperty command="SetInputArrayToProcess" element_types="0 0 0 0 2"
                            name="ColorArrayName" no_custom_default="1"
                            number_of_elements="5">
        <Documentation>The point array to render (its component or magnitude follows the
        colour map's vector mode).</Documentation>
        <RepresentedArrayListDomain name="array_list" input_domain_name="input_array_any">
          <RequiredProperties>
            <Property function="Input" name="Input" />
          </RequiredProperties>
        </RepresentedArrayListDomain>
      </StringVectorProperty>
      <DoubleVectorProperty command="SetPosition" default_values="0 0 0" name="Position"
                            number_of_elements="3">
        <DoubleRangeDomain name="range" />
      </DoubleVectorProperty>
      <DoubleVectorProperty command="SetScale" default_values="1 1 1" name="Scale"
                            number_of_elements="3">
        <DoubleRangeDomain name="range" />
      </DoubleVectorProperty>
      <DoubleVectorProperty command="SetOrientation" default_values="0 0 0" name="Orientation"
                            number_of_elements="3">
        <DoubleRangeDomain name="range" />
      </DoubleVectorProperty>
      <DoubleVectorProperty command="SetOrigin" default_values="0 0 0" name="Origin"
                            number_of_elements="3">
        <DoubleRangeDomain name="range" />
      </DoubleVectorProperty>
      <IntVectorProperty command="SetPickable" default_values="1" name="Pickable"
                         number_of_elements="1">
        <Hints>
          <NoDefault />
        </Hints>
        <BooleanDomain name="bool" />
      </IntVectorProperty>
      <ProxyProperty command="SetColor" name="LookupTable">
        <ProxyGroupDomain name="groups">
          <Group name="transfer_functions" />
        </ProxyGroupDomain>
      </ProxyProperty>
      <IntVectorProperty command="SetMapScalars" default_values="1" name="MapScalars"
                         number_of_elements="1">
        <BooleanDomain name="bool" />
      </IntVectorProperty>
      <ProxyProperty command="SetScalarOpacity" name="ScalarOpacityFunction">
        <ProxyGroupDomain name="groups">
          <Group name="piecewise_functions" />
        </ProxyGroupDomain>
      </ProxyProperty>
      <DoubleVectorProperty command="SetScalarOpacityUnitDistance" default_values="1"
                            name="ScalarOpacityUnitDistance" number_of_elements="1">
        <BoundsDomain mode="approximate_cell_length" name="bounds">
          <RequiredProperties>
            <Property function="Input" name="Input" />
          </RequiredProperties>
        </BoundsDomain>
        <Documentation>The distance over which a sample's table opacity accumulates (VTK's
        convention, used by the Physical opacity mode).</Documentation>
      </DoubleVectorProperty>

      <IntVectorProperty command="SetInterpolationMode" default_values="0"
                         name="BezierInterpolation" label="Interpolation"
                         number_of_elements="1">
        <EnumerationDomain name="enum">
          <Entry text="Tricubic" value="0" />
          <Entry text="Trilinear" value="1" />
        </EnumerationDomain>
        <Documentation>Structured grids: tricubic Bezier cells by Catmull-Rom (C1 shape and
        data across cells) or trilinear cells. Bezier hexahedra render with their own
        degrees.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty command="SetTension" default_values="1" name="Tension"
                            number_of_elements="1">
        <DoubleRangeDomain name="range" min="0" max="2" />
        <Documentation>Catmull-Rom tension beta of the tricubic cells (1: the classic
        spline, 0: flat tangents).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty command="SetUseMonotoneLimiter" default_values="0"
                         name="UseMonotoneLimiter" number_of_elements="1"
                         panel_visibility="advanced">
        <BooleanDomain name="bool" />
        <Documentation>Keep the tricubic data inside each cell's neighbour range (no invented
        extrema near shocks).</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty command="SetStepScale" default_values="1" name="StepScale"
                            number_of_elements="1">
        <DoubleRangeDomain name="range" min="0.05" max="8" />
        <Documentation>The rendering throttle: forward-difference steps per pixel of each
        cell's projected control polygons. Smaller is faster and coarser; the scan conversion
        is watertight at any value.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty command="SetOpacityMode" default_values="0" name="OpacityMode"
                         number_of_elements="1">
        <EnumerationDomain name="enum">
          <Entry text="Physical" value="0" />
          <Entry text="Per Layer" value="1" />
          <Entry text="None" value="2" />
        </EnumerationDomain>
        <Documentation>Physical: opacity per physical path length over the Scalar Opacity
        Unit Distance (as VTK's ray casters). Per Layer: the paper's eq. 8, each cell as one
        voxel of the table opacity. None: the raw table opacity per segment.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty command="SetUseThicknessCorrection" default_values="0"
                         name="UseThicknessCorrection" number_of_elements="1"
                         panel_visibility="advanced">
        <BooleanDomain name="bool" />
        <Documentation>Per Layer only: the paper's non-linear transfer function, thickness
        N = Gamma ln(m), m the smallest cell count along i, j, k.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty command="SetGamma" default_values="1" name="Gamma"
                            number_of_elements="1" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0.01" max="100" />
        <Documentation>Gamma of the non-linear transfer function.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty command="SetSortMode" default_values="1" name="SortMode"
                         number_of_elements="1" panel_visibility="advanced">
        <EnumerationDomain name="enum">
          <Entry text="Min Z" value="0" />
          <Entry text="Topological" value="1" />
        </EnumerationDomain>
        <Documentation>Visibility order of the cells: through shared faces for the eye point
        (Topological) or by smallest depth (Min Z, the paper's).</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty command="SetImageSampleDistance" default_values="1"
                            name="ImageSampleDistance" number_of_elements="1"
                            panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0.1" max="100" />
        <Documentation>Screen pixels per volume image pixel in still renders and
        screenshots.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty command="SetLODImageSampleDistance" default_values="2"
                            name="LODImageSampleDistance" label="Interactive Image Sample Distance"
                            number_of_elements="1" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0.1" max="100" />
        <Documentation>Screen pixels per volume image pixel while interacting
        (LOD renders).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty command="SetNumberOfThreads" default_values="0"
                         name="NumberOfThreads" number_of_elements="1"
                         panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="256" />
        <Documentation>Threads of the renderer, 0 for all cores.</Documentation>
      </IntVectorProperty>
    </RepresentationProxy>

    <Extension name="StructuredGridRepresentation">
      <RepresentationType subproxy="BezierVolumeRepresentation" text="Bezier Volume" />
      <SubProxy>
        <Proxy name="BezierVolumeRepresentation" proxygroup="representations"
               proxyname="BezierVolumeRepresentation" />
        <ShareProperties subproxy="VolumeRepresentation">
          <Exception name="Input" />
          <Exception name="Visibility" />
        </ShareProperties>
        <ExposedProperties>
          <PropertyGroup label="Bezier Volume">
            <Property name="BezierInterpolation" />
            <Property name="Tension" />
            <Property name="UseMonotoneLimiter" />
            <Property name="StepScale" />
            <Property name="OpacityMode" />
            <Property name="UseThicknessCorrection" />
            <Property name="Gamma" />
            <Property name="SortMode" />
            <Property name="ImageSampleDistance" />
            <Property name="LODImageSampleDistance" />
            <Property name="NumberOfThreads" />
            <Hints>
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                       property="Representation" value="Bezier Volume" />
            </Hints>
          </PropertyGroup>
        </ExposedProperties>
      </SubProxy>
    </Extension>

    <Extension name="UnstructuredGridRepresentation">
      <RepresentationType subproxy="BezierVolumeRepresentation" text="Bezier Volume" />
      <SubProxy>
        <Proxy name="BezierVolumeRepresentation" proxygroup="representations"
               proxyname="BezierVolumeRepresentation" />
        <ShareProperties subproxy="VolumeRepresentation">
          <Exception name="Input" />
          <Exception name="Visibility" />
        </ShareProperties>
        <ExposedProperties>
          <PropertyGroup label="Bezier Volume">
            <Property name="BezierInterpolation" />
            <Property name="Tension" />
            <Property name="UseMonotoneLimiter" />
            <Property name="StepScale" />
            <Property name="OpacityMode" />
            <Property name="UseThicknessCorrection" />
            <Property name="Gamma" />
            <Property name="SortMode" />
            <Property name="ImageSampleDistance" />
            <Property name="LODImageSampleDistance" />
            <Property name="NumberOfThreads" />
            <Hints>
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                       property="Representation" value="Bezier Volume" />
            </Hints>
          </PropertyGroup>
        </ExposedProperties>
      </SubProxy>
    </Extension>
  </ProxyGroup>
</ServerManagerConfiguration>
