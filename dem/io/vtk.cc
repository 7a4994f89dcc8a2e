#include "dem/io/vtk.h"

#include "coupling/common/output.h"
#include "coupling/common/temporary_file.h"

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkCellData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataWriter.h>

#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace viscol::dem
{
namespace
{
vtkNew<vtkDoubleArray> vector_array(const char* name, std::size_t n)
{
  vtkNew<vtkDoubleArray> a;
  a->SetName(name);
  a->SetNumberOfComponents(3);
  a->SetNumberOfTuples(static_cast<vtkIdType>(n));
  return a;
}

void write_polydata(vtkPolyData* data, const std::string& path)
{
  vtkNew<vtkXMLPolyDataWriter> w;
  const std::string tmp = temporary_name_beside(path, ".vtp");
  w->SetFileName(tmp.c_str());
  w->SetInputData(data);
  w->SetDataModeToBinary();
  if (w->Write() != 1)
  {
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot write " + path);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
  {
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot rename " + tmp + " to " + path);
  }
}

std::string pvd(const std::vector<std::pair<double, std::string>>& frames)
{
  std::ostringstream o;
  o.precision(17);
  o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
  for (const auto& [t, f] : frames)
    o << "    <DataSet timestep=\"" << t << "\" group=\"\" part=\"0\" file=\"" << f << "\"/>\n";
  o << "  </Collection>\n</VTKFile>\n";
  return o.str();
}
}  // namespace

void write_particles_vtp(const Simulation& sim, const std::string& path)
{
  const ParticleSet& p = sim.particles();
  const std::size_t n = p.size();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(n));
  vtkNew<vtkCellArray> verts;
  auto v = vector_array("velocity", n), w = vector_array("angular_velocity", n),
       f = vector_array("force", n);
  vtkNew<vtkDoubleArray> r;
  r->SetName("radius");
  r->SetNumberOfTuples(static_cast<vtkIdType>(n));
  vtkNew<vtkIntArray> contacts, group;
  contacts->SetName("contacts");
  contacts->SetNumberOfTuples(static_cast<vtkIdType>(n));
  group->SetName("group");
  group->SetNumberOfTuples(static_cast<vtkIdType>(n));
  vtkNew<vtkDoubleArray> id;
  id->SetName("id");
  id->SetNumberOfTuples(static_cast<vtkIdType>(n));
  const std::vector<int> c = sim.contact_counts();
  for (std::size_t i = 0; i < n; ++i)
  {
    const vtkIdType k = static_cast<vtkIdType>(i);
    points->SetPoint(k, p.x[i], p.y[i], p.z[i]);
    verts->InsertNextCell(1, &k);
    v->SetTuple3(k, p.vx[i], p.vy[i], p.vz[i]);
    w->SetTuple3(k, p.wx[i], p.wy[i], p.wz[i]);
    f->SetTuple3(k, p.fx[i], p.fy[i], p.fz[i]);
    r->SetValue(k, p.radius[i]);
    contacts->SetValue(k, c[i]);
    group->SetValue(k, p.group[i]);
    id->SetValue(k, static_cast<double>(p.id[i]));
  }
  vtkNew<vtkPolyData> data;
  data->SetPoints(points);
  data->SetVerts(verts);
  for (vtkDataArray* a : std::initializer_list<vtkDataArray*>{r, v, w, f, contacts, group, id})
    data->GetPointData()->AddArray(a);
  data->GetPointData()->SetActiveScalars("radius");
  write_polydata(data, path);
}

void write_contacts_vtp(const Simulation& sim, const std::string& path)
{
  const ParticleSet& p = sim.particles();
  const std::vector<PairRecord> pairs = sim.pairs();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<vtkCellArray> lines;
  vtkNew<vtkDoubleArray> fn, ft, fl, overlap;
  fn->SetName("normal_force");
  ft->SetName("tangential_force");
  fl->SetName("lubrication_force");
  overlap->SetName("overlap");
  for (const PairRecord& r : pairs)
  {
    const Vec3 a = p.position(r.i), b = a - r.branch;
    const vtkIdType ia = points->InsertNextPoint(a.x, a.y, a.z);
    const vtkIdType ib = points->InsertNextPoint(b.x, b.y, b.z);
    const vtkIdType ids[2] = {ia, ib};
    lines->InsertNextCell(2, ids);
    const Vec3 nrm = (1.0 / norm(r.branch)) * r.branch;
    const double n_part = dot(r.contact_force, nrm);
    fn->InsertNextValue(n_part);
    ft->InsertNextValue(norm(r.contact_force - n_part * nrm));
    fl->InsertNextValue(norm(r.lubrication_force));
    overlap->InsertNextValue(r.overlap);
  }
  vtkNew<vtkPolyData> data;
  data->SetPoints(points);
  data->SetLines(lines);
  for (vtkDataArray* a : std::initializer_list<vtkDataArray*>{fn, ft, fl, overlap})
    data->GetCellData()->AddArray(a);
  write_polydata(data, path);
}

VtkSeries::VtkSeries(std::string directory, std::string name, bool contacts)
    : dir(std::move(directory)), base(std::move(name)), with_contacts(contacts)
{
}

void VtkSeries::write(const Simulation& sim)
{
  char buf[32];
  std::snprintf(buf, sizeof buf, "_%05zu.vtp", frames.size());
  const std::string file = base + buf;
  write_particles_vtp(sim, dir + "/" + file);
  frames.emplace_back(sim.time(), file);
  write_file_atomically(dir + "/" + base + ".pvd", pvd(frames));
  if (with_contacts)
  {
    const std::string cfile = base + "_contacts" + buf;
    write_contacts_vtp(sim, dir + "/" + cfile);
    contact_frames.emplace_back(sim.time(), cfile);
    write_file_atomically(dir + "/" + base + "_contacts.pvd", pvd(contact_frames));
  }
}

void VtkSeries::adopt(double time)
{
  char buf[32];
  std::snprintf(buf, sizeof buf, "_%05zu.vtp", frames.size());
  frames.emplace_back(time, base + buf);
  if (with_contacts)
    contact_frames.emplace_back(time, base + "_contacts" + buf);
}

}  // namespace viscol::dem
