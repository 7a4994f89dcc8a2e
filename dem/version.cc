// Placeholder translation unit so that viscol_dem exists before the DEM core lands (issue #3).
namespace viscol::dem
{
const char* library_name() { return "viscol_dem"; }
}  // namespace viscol::dem
