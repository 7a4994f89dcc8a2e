// Placeholder translation unit so that viscol_continuum exists before its solvers land (#6, #7).
namespace viscol::continuum
{
const char* library_name() { return "viscol_continuum"; }
}  // namespace viscol::continuum
