#pragma once
// Private to src/io: GDAL's C API, resolved from libgdal at run time (dlopen) on first
// use. Linking libgdal into the program maps it and its hundred-odd dependencies at
// every start-up (70-100 ms of CPU, most of a small run), although only three readers
// and writers need it: elevation rasters, KML airspace and the GeoTIFF map
// (docs/architecture.md, "GDAL is loaded on first use"). The C API is GDAL's stable ABI;
// its headers give the declarations, so every entry point below has exactly the type
// the header declares and a mismatch does not compile.
//
// Code in src/ must call GDAL only through gdal_api(): a direct call would make the
// program link libgdal again (the link of the uavplan executable then fails with an
// undefined symbol, and tests/cli/no_gdal_at_start_up.cmake checks its dependencies).
#include <cpl_error.h>
#include <cpl_minixml.h>
#include <cpl_vsi.h>
#include <gdal.h>
#include <ogr_srs_api.h>

#include <string>

namespace uavplan::io_detail {

/// The GDAL entry points uavplan uses, named as in GDAL's headers.
struct GdalApi {
  // Errors (cpl_error.h)
  decltype(&::CPLPushErrorHandler) CPLPushErrorHandler = nullptr;
  decltype(&::CPLPopErrorHandler) CPLPopErrorHandler = nullptr;
  decltype(&::CPLQuietErrorHandler) CPLQuietErrorHandler = nullptr;
  decltype(&::CPLErrorReset) CPLErrorReset = nullptr;
  decltype(&::CPLGetLastErrorType) CPLGetLastErrorType = nullptr;
  decltype(&::CPLGetLastErrorMsg) CPLGetLastErrorMsg = nullptr;
  // XML (cpl_minixml.h), for KML
  decltype(&::CPLParseXMLString) CPLParseXMLString = nullptr;
  decltype(&::CPLDestroyXMLNode) CPLDestroyXMLNode = nullptr;
  // Datasets, drivers and bands (gdal.h)
  decltype(&::GDALAllRegister) GDALAllRegister = nullptr;
  decltype(&::GDALOpenEx) GDALOpenEx = nullptr;
  decltype(&::GDALClose) GDALClose = nullptr;
  decltype(&::GDALGetDriverByName) GDALGetDriverByName = nullptr;
  decltype(&::GDALCreate) GDALCreate = nullptr;
  decltype(&::GDALGetDatasetDriver) GDALGetDatasetDriver = nullptr;
  decltype(&::GDALGetDescription) GDALGetDescription = nullptr;
  decltype(&::GDALSetDescription) GDALSetDescription = nullptr;
  decltype(&::GDALSetMetadataItem) GDALSetMetadataItem = nullptr;
  decltype(&::GDALGetRasterXSize) GDALGetRasterXSize = nullptr;
  decltype(&::GDALGetRasterYSize) GDALGetRasterYSize = nullptr;
  decltype(&::GDALGetRasterCount) GDALGetRasterCount = nullptr;
  decltype(&::GDALGetRasterBand) GDALGetRasterBand = nullptr;
  decltype(&::GDALGetGeoTransform) GDALGetGeoTransform = nullptr;
  decltype(&::GDALSetGeoTransform) GDALSetGeoTransform = nullptr;
  decltype(&::GDALInvGeoTransform) GDALInvGeoTransform = nullptr;
  decltype(&::GDALGetSpatialRef) GDALGetSpatialRef = nullptr;
  decltype(&::GDALSetSpatialRef) GDALSetSpatialRef = nullptr;
  decltype(&::GDALFlushCache) GDALFlushCache = nullptr;
  decltype(&::GDALRasterIO) GDALRasterIO = nullptr;
  decltype(&::GDALGetRasterNoDataValue) GDALGetRasterNoDataValue = nullptr;
  decltype(&::GDALGetRasterScale) GDALGetRasterScale = nullptr;
  decltype(&::GDALGetRasterOffset) GDALGetRasterOffset = nullptr;
  decltype(&::GDALGetRasterUnitType) GDALGetRasterUnitType = nullptr;
  decltype(&::GDALSetRasterUnitType) GDALSetRasterUnitType = nullptr;
  // Coordinate reference systems (ogr_srs_api.h)
  decltype(&::OSRNewSpatialReference) OSRNewSpatialReference = nullptr;
  decltype(&::OSRClone) OSRClone = nullptr;
  decltype(&::OSRRelease) OSRRelease = nullptr;
  decltype(&::OSRExportToWktEx) OSRExportToWktEx = nullptr;
  decltype(&::OSRSetWellKnownGeogCS) OSRSetWellKnownGeogCS = nullptr;
  decltype(&::OSRSetAxisMappingStrategy) OSRSetAxisMappingStrategy = nullptr;
  decltype(&::OSRIsSame) OSRIsSame = nullptr;
  decltype(&::OSRImportFromProj4) OSRImportFromProj4 = nullptr;
  decltype(&::OSRSetProjCS) OSRSetProjCS = nullptr;
  decltype(&::OCTNewCoordinateTransformation) OCTNewCoordinateTransformation = nullptr;
  decltype(&::OCTDestroyCoordinateTransformation) OCTDestroyCoordinateTransformation = nullptr;
  decltype(&::OCTTransform) OCTTransform = nullptr;
  // Memory that GDAL allocated (cpl_vsi.h)
  decltype(&::VSIFree) VSIFree = nullptr;
};

/// The soname (or path) gdal_api() opens: UAVPLAN_GDAL_LIBRARY when set (tests use it to
/// make GDAL unloadable), otherwise the soname of the libgdal found at configure time.
std::string gdal_library_name();

/// GDAL's entry points, loaded on the first call and kept for the life of the process
/// (never unloaded: GDAL's drivers keep global state). Thread-safe: the library is opened
/// and its symbols resolved in a function-local static. When libgdal cannot be opened or
/// lacks a symbol, throws InputError(file, field, reason) naming the library, where it was
/// looked for and why it failed, so that the command that needed GDAL exits with code 2;
/// the failure is remembered, each later call throws the same reason.
const GdalApi& gdal_api(const std::string& file, const std::string& field);

/// An open dataset, closed (and so, when written, flushed) when it goes out of scope.
class GdalDataset {
 public:
  GdalDataset(const GdalApi& gdal, GDALDatasetH handle) : gdal_(gdal), handle_(handle) {}
  ~GdalDataset() {
    if (handle_ != nullptr) gdal_.GDALClose(handle_);
  }
  GdalDataset(const GdalDataset&) = delete;
  GdalDataset& operator=(const GdalDataset&) = delete;
  GDALDatasetH get() const noexcept { return handle_; }

 private:
  const GdalApi& gdal_;
  GDALDatasetH handle_;
};

}  // namespace uavplan::io_detail
