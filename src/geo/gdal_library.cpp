#include "gdal_library.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <cstddef>
#include <cstdlib>
#include <optional>
#include <utility>

#include "uavplan/core/input_error.hpp"

#ifndef UAVPLAN_GDAL_SONAME
#error "UAVPLAN_GDAL_SONAME (the soname of libgdal, found at configure time) must be defined"
#endif

namespace uavplan::io_detail {

namespace {

/// The opened library, or why it could not be opened.
struct LoadedGdal {
  GdalApi api;
  std::optional<std::string> failure;
};

/// The entry points a library lacks: how many, and the first few by name.
struct Missing {
  std::size_t count = 0;
  std::string names;
};

template <class Function>
void resolve(void* library, const char* name, Function& entry, Missing& missing) {
  // dlsym returns an object pointer; POSIX guarantees it converts to the function's type.
  entry = reinterpret_cast<Function>(::dlsym(library, name));
  if (entry != nullptr) return;
  if (++missing.count <= 3) missing.names += std::string(missing.count > 1 ? ", " : "") + name;
}

LoadedGdal load(const std::string& name) {
  LoadedGdal out;
  // RTLD_NOW: a missing dependency of libgdal shows here, as a message, not later as a
  // crash. RTLD_LOCAL: nothing else in the process resolves symbols against it.
  void* library = ::dlopen(name.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (library == nullptr) {
    const char* why = ::dlerror();
    out.failure = "GDAL is needed here, but its library " + name +
                  " cannot be loaded (the dynamic loader looked in LD_LIBRARY_PATH, the ld.so cache "
                  "and the system library directories): " +
                  (why ? why : "unknown reason") + "; install GDAL's shared library (scripts/setup.sh)";
    return out;
  }
  GdalApi& a = out.api;
  Missing missing;
  resolve(library, "CPLPushErrorHandler", a.CPLPushErrorHandler, missing);
  resolve(library, "CPLPopErrorHandler", a.CPLPopErrorHandler, missing);
  resolve(library, "CPLQuietErrorHandler", a.CPLQuietErrorHandler, missing);
  resolve(library, "CPLErrorReset", a.CPLErrorReset, missing);
  resolve(library, "CPLGetLastErrorType", a.CPLGetLastErrorType, missing);
  resolve(library, "CPLGetLastErrorMsg", a.CPLGetLastErrorMsg, missing);
  resolve(library, "CPLParseXMLString", a.CPLParseXMLString, missing);
  resolve(library, "CPLDestroyXMLNode", a.CPLDestroyXMLNode, missing);
  resolve(library, "GDALAllRegister", a.GDALAllRegister, missing);
  resolve(library, "GDALOpenEx", a.GDALOpenEx, missing);
  resolve(library, "GDALClose", a.GDALClose, missing);
  resolve(library, "GDALGetDriverByName", a.GDALGetDriverByName, missing);
  resolve(library, "GDALCreate", a.GDALCreate, missing);
  resolve(library, "GDALGetDatasetDriver", a.GDALGetDatasetDriver, missing);
  resolve(library, "GDALGetDescription", a.GDALGetDescription, missing);
  resolve(library, "GDALSetDescription", a.GDALSetDescription, missing);
  resolve(library, "GDALSetMetadataItem", a.GDALSetMetadataItem, missing);
  resolve(library, "GDALGetRasterXSize", a.GDALGetRasterXSize, missing);
  resolve(library, "GDALGetRasterYSize", a.GDALGetRasterYSize, missing);
  resolve(library, "GDALGetRasterCount", a.GDALGetRasterCount, missing);
  resolve(library, "GDALGetRasterBand", a.GDALGetRasterBand, missing);
  resolve(library, "GDALGetGeoTransform", a.GDALGetGeoTransform, missing);
  resolve(library, "GDALSetGeoTransform", a.GDALSetGeoTransform, missing);
  resolve(library, "GDALInvGeoTransform", a.GDALInvGeoTransform, missing);
  resolve(library, "GDALGetSpatialRef", a.GDALGetSpatialRef, missing);
  resolve(library, "GDALSetSpatialRef", a.GDALSetSpatialRef, missing);
  resolve(library, "GDALFlushCache", a.GDALFlushCache, missing);
  resolve(library, "GDALRasterIO", a.GDALRasterIO, missing);
  resolve(library, "GDALGetRasterNoDataValue", a.GDALGetRasterNoDataValue, missing);
  resolve(library, "GDALGetRasterScale", a.GDALGetRasterScale, missing);
  resolve(library, "GDALGetRasterOffset", a.GDALGetRasterOffset, missing);
  resolve(library, "GDALGetRasterUnitType", a.GDALGetRasterUnitType, missing);
  resolve(library, "GDALSetRasterUnitType", a.GDALSetRasterUnitType, missing);
  resolve(library, "OSRNewSpatialReference", a.OSRNewSpatialReference, missing);
  resolve(library, "OSRClone", a.OSRClone, missing);
  resolve(library, "OSRRelease", a.OSRRelease, missing);
  resolve(library, "OSRExportToWktEx", a.OSRExportToWktEx, missing);
  resolve(library, "OSRSetWellKnownGeogCS", a.OSRSetWellKnownGeogCS, missing);
  resolve(library, "OSRSetAxisMappingStrategy", a.OSRSetAxisMappingStrategy, missing);
  resolve(library, "OSRIsSame", a.OSRIsSame, missing);
  resolve(library, "OSRImportFromProj4", a.OSRImportFromProj4, missing);
  resolve(library, "OSRSetProjCS", a.OSRSetProjCS, missing);
  resolve(library, "OCTNewCoordinateTransformation", a.OCTNewCoordinateTransformation, missing);
  resolve(library, "OCTDestroyCoordinateTransformation", a.OCTDestroyCoordinateTransformation, missing);
  resolve(library, "OCTTransform", a.OCTTransform, missing);
  resolve(library, "VSIFree", a.VSIFree, missing);
  if (missing.count > 0) {
    // Not GDAL, or an older one than the headers uavplan was built with. It stays open
    // (its initialisers have run and may have registered destructors) but is not used.
    const std::size_t more = missing.count - std::min<std::size_t>(missing.count, 3);
    out.failure = "GDAL is needed here, but the library " + name + " lacks " + missing.names +
                  (more > 0 ? " and " + std::to_string(more) + " more of GDAL's functions" : std::string()) +
                  " (not GDAL, or older than the one uavplan was built with, " UAVPLAN_GDAL_SONAME ")";
    return out;
  }
  return out;
}

}  // namespace

std::string gdal_library_name() {
  const char* override_name = std::getenv("UAVPLAN_GDAL_LIBRARY");
  return override_name != nullptr && *override_name != '\0' ? override_name : UAVPLAN_GDAL_SONAME;
}

const GdalApi& gdal_api(const std::string& file, const std::string& field) {
  static const LoadedGdal loaded = load(gdal_library_name());
  if (loaded.failure) throw InputError(file, field, *loaded.failure);
  return loaded.api;
}

}  // namespace uavplan::io_detail
