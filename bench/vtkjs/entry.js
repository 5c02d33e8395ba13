// entry.js - what bench/browser.js runs of vtk.js, bundled by esbuild into
// vtk_mc.js (an IIFE defining window.vtkMarchingCubes).
import vtkImageData from '@kitware/vtk.js/Common/DataModel/ImageData';
import vtkDataArray from '@kitware/vtk.js/Common/Core/DataArray';
import vtkImageMarchingCubes from '@kitware/vtk.js/Filters/General/ImageMarchingCubes';

// samples: a typed array (x fastest), dims [nx, ny, nz], spacing, origin.
// Returns a function of the level that runs the filter and returns
// {ms, points, triangles}.
window.vtkMarchingCubes = function (samples, dims, spacing, origin, normals) {
  const image = vtkImageData.newInstance({ spacing, origin });
  image.setDimensions(dims);
  image.getPointData().setScalars(vtkDataArray.newInstance({ numberOfComponents: 1, values: samples }));
  const mc = vtkImageMarchingCubes.newInstance({ contourValue: 0, computeNormals: !!normals,
                                                 mergePoints: true });
  mc.setInputData(image);
  return function (level) {
    const t0 = performance.now();
    mc.setContourValue(level);
    mc.update();
    const out = mc.getOutputData();
    const ms = performance.now() - t0;
    return { ms, points: out.getNumberOfPoints(), triangles: out.getPolys().getNumberOfCells() };
  };
};
