/**
 * \file pcl_decoration_module.cpp
 * \brief The Python module pcl_decoration (pybind11): DecorationSegmentationPipeline and
 *        MedialAxisEstimation on numpy arrays (docs/design.md §7).
 *
 *   import pcl_decoration
 *   labels = pcl_decoration.segment(xyz)                  # (N, 3) float32/float64 -> (N,) uint32
 *   labels, heights = pcl_decoration.segment(xyz, method="template", return_heights=True)
 *   labels, filled = pcl_decoration.segment(xyz, return_filled=True)   # (M, 3): the holes filled
 *   axis = pcl_decoration.medial_axis(xyz)                # (M, 14) float32, AXIS_COLUMNS
 *
 * Every field of DecorationSegmentationParameters is a keyword argument of segment(): the top
 * level ones by their own name, the stages' ones by the stage's member name and their own
 * (axis_step, segmentation_threshold, base_surface_knot_spacing, refinement_blob_threshold); the
 * enums as the segment tool's option values ("refined" / "template", "centred" / "l1" / "pca",
 * "foot-top" / "literal"). medial_axis() takes the fields of MedialAxisParameters by their own
 * names. The defaults are those of the default-constructed structs (default_parameters()).
 *
 * The labels are the segment tool's on the same float32 points, bit for bit: the points go into
 * a pcl::PointCloud<pcl::PointXYZ> in their order, float64 rounded to float32 as the tool's loader
 * does (static_cast), non-finite points kept (the pipeline skips them, label 0) and is_dense set
 * as the loader sets it; the same pipeline then runs with the same parameters.
 */

#include <pcl_decoration/decoration_segmentation_pipeline.h>
#include <pcl_decoration/medial_axis_estimation.h>

#include <pcl/console/print.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

namespace py = pybind11;

namespace
{
using pcl_decoration::DecorationSegmentationParameters;
using pcl_decoration::MedialAxisParameters;

// ---------------------------------------------------------------------------------------------
// Keyword values: each kind of field takes the Python values that mean it (a bool only True or
// False, a count only an integer, a length any real number) and refuses the others with a
// TypeError naming the keyword. Ranges are the library's to check (ValueError, its message).

std::string
typeName(py::handle value)
{
  return py::str(py::type::handle_of(value).attr("__name__"));
}

bool
isBool(py::handle value)
{
  return PyBool_Check(value.ptr()) || typeName(value) == "bool_";
}

void
assign(bool& target, py::handle value, const std::string& name)
{
  if (!isBool(value))
    throw py::type_error(name + " must be a bool, not " + typeName(value));
  target = value.cast<bool>();
}

long long
integer(py::handle value, const std::string& name)
{
  if (isBool(value) || !PyIndex_Check(value.ptr()))
    throw py::type_error(name + " must be an int, not " + typeName(value));
  const py::int_ number = py::reinterpret_steal<py::int_>(PyNumber_Index(value.ptr()));
  int overflow = 0;
  const long long result = PyLong_AsLongLongAndOverflow(number.ptr(), &overflow);
  if (overflow != 0)
    throw py::value_error(name + " is out of range");
  return result;
}

void
assign(double& target, py::handle value, const std::string& name)
{
  if (isBool(value) || PyUnicode_Check(value.ptr()) || PyBytes_Check(value.ptr()))
    throw py::type_error(name + " must be a real number, not " + typeName(value));
  const double number = PyFloat_AsDouble(value.ptr());
  if (number == -1. && PyErr_Occurred())
  {
    PyErr_Clear();
    throw py::type_error(name + " must be a real number, not " + typeName(value));
  }
  target = number;
}

// ---------------------------------------------------------------------------------------------
// The keyword table: one keyword per field of the library's parameter tables (parameterTable,
// parameter_table.h), the nested structs' fields prefixed with the member's name ("axis_step").

/** \brief Sets \a field of \a target from the Python \a value given as keyword \a name: a bool for
 *  a switch, one of its words for a choice (the segment tool's option values), an int within its
 *  type for a count, a real number otherwise (a float field rounds it, as the tools do). */
template <typename P>
void
setField(const pcl_decoration::ParameterField<P>& field, P& target, py::handle value, const std::string& name)
{
  using Kind = typename pcl_decoration::ParameterField<P>::Kind;
  if (field.kind == Kind::Switch)
  {
    bool on = false;
    assign(on, value, name);
    field.set(target, on ? 1. : 0.);
  }
  else if (field.kind == Kind::Choice)
  {
    if (!PyUnicode_Check(value.ptr()))
      throw py::type_error(name + " must be a str, not " + typeName(value));
    const std::string text = value.cast<std::string>();
    std::string words;
    for (const auto& [word, choice] : field.choices)
    {
      if (word == text)
      {
        field.set(target, choice);
        return;
      }
      words += (words.empty() ? "'" : ", '") + word + "'";
    }
    throw py::value_error(name + " must be one of " + words + ", not '" + text + "'");
  }
  else if (field.kind == Kind::Count)
  {
    const long long number = integer(value, name);
    field.set(target, static_cast<double>(number));
    if (field.get(target) != static_cast<double>(number))  // saturated at the field type's bounds
      throw py::value_error(name + " is out of range");
  }
  else
  {
    double number = 0.;
    assign(number, value, name);
    field.set(target, number);
  }
}

/** \brief \a field of \a p as Python gives it back: a real number as the shortest decimal that
 *  sets the field to the same value (0.35 for a float 0.35, not 0.3499999940395355), so that it
 *  round-trips as a keyword. */
template <typename P>
py::object
fieldValue(const pcl_decoration::ParameterField<P>& field, const P& p)
{
  using Kind = typename pcl_decoration::ParameterField<P>::Kind;
  const double value = field.get(p);
  if (field.kind == Kind::Switch)
    return py::bool_(value != 0.);
  if (field.kind == Kind::Choice)
    return py::str(field.shown(p));
  if (field.kind == Kind::Count)
    return py::int_(static_cast<long long>(value));
  for (int digits = 6; digits < 17; ++digits)
  {
    char text[40];
    std::snprintf(text, sizeof(text), "%.*g", digits, value);
    const double shortest = std::strtod(text, nullptr);
    P copy = p;
    field.set(copy, shortest);
    if (field.get(copy) == value)
      return py::float_(shortest);
  }
  return py::float_(value);  // 17 digits: exact
}

template <typename Struct>
struct Field
{
  std::string name;
  std::function<void(Struct&, py::handle, const std::string&)> set;
  std::function<py::object(const Struct&)> get;
};

/** \brief The keywords of the fields of \a Inner's table, each named \a prefix + the field's name,
 *  on the struct that \a inner gives of an \a Outer (the struct itself, or a member of it). */
template <typename Inner, typename Outer, typename Access>
void
addFields(std::vector<Field<Outer>>& fields, const std::string& prefix, Access inner)
{
  for (const auto& field : pcl_decoration::parameterTable<Inner>())
    fields.push_back(
        {prefix + field.name,
         [&field, inner](Outer& o, py::handle v, const std::string& n) { setField(field, inner(o), v, n); },
         [&field, inner](const Outer& o) { return fieldValue(field, inner(o)); }});
}

std::vector<Field<DecorationSegmentationParameters>>
pipelineFields()
{
  using P = DecorationSegmentationParameters;
  std::vector<Field<P>> fields;
  addFields<P>(
      fields, "", [](auto& p) -> auto& { return p; });
  addFields<MedialAxisParameters>(
      fields, "axis_", [](auto& p) -> auto& { return p.axis; });
  addFields<pcl_decoration::TemplateSegmentationParameters>(
      fields, "segmentation_", [](auto& p) -> auto& { return p.segmentation; });
  addFields<pcl_decoration::BSplineSurfaceParameters>(
      fields, "base_surface_", [](auto& p) -> auto& { return p.base_surface; });
  addFields<pcl_decoration::HeightRefinementParameters>(
      fields, "refinement_", [](auto& p) -> auto& { return p.refinement; });
  return fields;
}

std::vector<Field<MedialAxisParameters>>
axisFields()
{
  std::vector<Field<MedialAxisParameters>> fields;
  addFields<MedialAxisParameters>(
      fields, "", [](auto& p) -> auto& { return p; });
  return fields;
}

const std::vector<Field<DecorationSegmentationParameters>> pipeline_fields = pipelineFields();
const std::vector<Field<MedialAxisParameters>> axis_fields = axisFields();

/** \brief \a defaults with the keywords of \a kwargs set; a keyword that is no field is a TypeError
 *  as Python gives for an unexpected keyword argument (\a skip: the function's own keywords). */
template <typename Struct>
Struct
parametersFrom(const py::kwargs& kwargs, const std::vector<Field<Struct>>& fields, const char* function,
               const std::vector<std::string>& skip = {})
{
  Struct parameters;
  for (const auto& item : kwargs)
  {
    const std::string name = py::str(item.first);
    if (std::find(skip.begin(), skip.end(), name) != skip.end())
      continue;
    bool known = false;
    for (const auto& field : fields)
      if (name == field.name)
      {
        field.set(parameters, item.second, name);
        known = true;
        break;
      }
    if (!known)
      throw py::type_error(std::string(function) + "() got an unexpected keyword argument '" + name + "'");
  }
  return parameters;
}

template <typename Struct>
py::dict
defaultsOf(const std::vector<Field<Struct>>& fields)
{
  const Struct defaults{};
  py::dict result;
  for (const auto& field : fields)
    result[py::str(field.name)] = field.get(defaults);
  return result;
}

template <typename Struct>
std::string
keywordList(const std::vector<Field<Struct>>& fields)
{
  std::string text;
  for (const auto& [name, value] : defaultsOf(fields))  // a dict keeps the fields' order
    text += "\n    " + std::string(py::str(name)) + "=" + std::string(py::repr(value));
  return text;
}

// ---------------------------------------------------------------------------------------------
// Points in, labels and arrays out.

/** \brief The rows of \a xyz as float32 points in their order (float64 rounded as the tool's
 *  loader rounds, static_cast; non-finite points kept, is_dense as the loader sets it). */
template <typename Scalar>
void
copyPoints(const py::array& xyz, pcl::PointCloud<pcl::PointXYZ>& cloud)
{
  const auto array = py::array_t<Scalar>::ensure(xyz);
  const auto view = array.template unchecked<2>();
  const auto n = static_cast<std::size_t>(view.shape(0));
  cloud.resize(n);
  cloud.width = static_cast<std::uint32_t>(n);
  cloud.height = 1;
  bool dense = true;
  for (std::size_t i = 0; i < n; ++i)
  {
    pcl::PointXYZ& p = cloud[i];
    const auto row = static_cast<py::ssize_t>(i);
    p.x = static_cast<float>(view(row, 0));
    p.y = static_cast<float>(view(row, 1));
    p.z = static_cast<float>(view(row, 2));
    dense = dense && std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
  }
  cloud.is_dense = dense;
}

pcl::PointCloud<pcl::PointXYZ>::Ptr
cloudFrom(const py::handle& object)
{
  if (!py::isinstance<py::array>(object))
    throw py::type_error("xyz must be a numpy array of shape (N, 3), not " + typeName(object));
  const auto xyz = py::reinterpret_borrow<py::array>(object);
  const py::dtype dtype = xyz.dtype();
  if (dtype.kind() != 'f' || (dtype.itemsize() != 4 && dtype.itemsize() != 8))
    throw py::type_error("xyz must be a float32 or float64 array, not " + std::string(py::str(py::handle(dtype))));
  if (xyz.ndim() != 2 || xyz.shape(1) != 3)
  {
    std::string shape;
    for (py::ssize_t k = 0; k < xyz.ndim(); ++k)
      shape += (k ? ", " : "") + std::to_string(xyz.shape(k));
    throw py::value_error("xyz must have shape (N, 3), not (" + shape + (xyz.ndim() == 1 ? ",)" : ")"));
  }
  if (static_cast<std::uint64_t>(xyz.shape(0)) > std::numeric_limits<std::uint32_t>::max())
    throw py::value_error("xyz has more points than a PCL cloud holds");
  const pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  if (dtype.itemsize() == 4)
    copyPoints<float>(xyz, *cloud);
  else
    copyPoints<double>(xyz, *cloud);
  return cloud;
}

/** \brief PCL's console quiet while a call runs: the library's errors come back as exceptions,
 *  and PCL's copy of them on stderr would only repeat them (the segment tool silences it alike).
 *  The console level is the process's, so the calls running at once (the GIL released) share one
 *  count: the first sets L_ALWAYS, the last to finish puts back the level it found. */
class QuietPclConsole
{
public:
  QuietPclConsole()
  {
    State& s = state();
    const std::lock_guard<std::mutex> lock(s.mutex);
    if (s.depth++ == 0)
    {
      s.saved = pcl::console::getVerbosityLevel();
      pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
    }
  }
  ~QuietPclConsole()
  {
    State& s = state();
    const std::lock_guard<std::mutex> lock(s.mutex);
    if (--s.depth == 0)
      pcl::console::setVerbosityLevel(s.saved);
  }
  QuietPclConsole(const QuietPclConsole&) = delete;
  QuietPclConsole& operator=(const QuietPclConsole&) = delete;

private:
  struct State
  {
    std::mutex mutex;
    int depth = 0;
    pcl::console::VERBOSITY_LEVEL saved = pcl::console::L_INFO;
  };
  static State&
  state()
  {
    static State shared;  // one per process, as PCL's level is
    return shared;
  }
};

py::object
segment(const py::object& xyz, const py::kwargs& kwargs)
{
  bool return_heights = false, return_filled = false;
  if (kwargs.contains("return_heights"))
    assign(return_heights, kwargs["return_heights"], "return_heights");
  if (kwargs.contains("return_filled"))
    assign(return_filled, kwargs["return_filled"], "return_filled");
  const DecorationSegmentationParameters parameters =
      parametersFrom(kwargs, pipeline_fields, "segment", {"return_heights", "return_filled"});
  const pcl::PointCloud<pcl::PointXYZ>::Ptr cloud = cloudFrom(xyz);

  pcl_decoration::DecorationSegmentationPipeline<pcl::PointXYZ> pipeline;
  std::vector<std::uint32_t> labels;
  pcl::PointCloud<pcl::PointNormal> generated;
  {
    py::gil_scoped_release released;
    const QuietPclConsole quiet;
    pipeline.setInputCloud(cloud);
    pipeline.setParameters(parameters);
    std::vector<pcl::PointIndices> parts;
    pipeline.segment(parts);
    if (pipeline.getErrorMessage().empty())
      labels = pcl_decoration::partLabels(parts, cloud->size());
    if (pipeline.getErrorMessage().empty() && return_filled)
      pipeline.fillHoles(generated);
  }
  if (!pipeline.getErrorMessage().empty())
    throw py::value_error(pipeline.getErrorMessage());

  py::array_t<std::uint32_t> result(static_cast<py::ssize_t>(labels.size()));
  std::copy(labels.begin(), labels.end(), result.mutable_data());
  if (!return_heights && !return_filled)
    return std::move(result);
  py::tuple results(1 + (return_heights ? 1 : 0) + (return_filled ? 1 : 0));
  py::ssize_t next = 0;
  results[next++] = result;
  if (return_heights)
  {
    py::array_t<float> heights(static_cast<py::ssize_t>(cloud->size()));
    const std::vector<float>& h = pipeline.getHeights();
    if (h.size() == cloud->size())
      std::copy(h.begin(), h.end(), heights.mutable_data());
    else  // the Template method has no base surface
      std::fill(heights.mutable_data(), heights.mutable_data() + heights.size(),
                std::numeric_limits<float>::quiet_NaN());
    results[next++] = heights;
  }
  if (return_filled)
  {
    py::array_t<float> filled({static_cast<py::ssize_t>(generated.size()), py::ssize_t(3)});
    auto out = filled.mutable_unchecked<2>();
    for (std::size_t k = 0; k < generated.size(); ++k)
      for (py::ssize_t c = 0; c < 3; ++c)
        out(static_cast<py::ssize_t>(k), c) = generated[k].data[c];
    results[next++] = filled;
  }
  return std::move(results);
}

/** \brief The columns of medial_axis(): the fields of pcl_decoration::AxisPoint. */
const char* const axis_columns[] = {"x",          "y",          "z",        "tangent_x", "tangent_y",
                                    "tangent_z",  "normal_x",   "normal_y", "normal_z",  "binormal_x",
                                    "binormal_y", "binormal_z", "radius",   "arc_length"};
constexpr py::ssize_t axis_column_count = sizeof(axis_columns) / sizeof(axis_columns[0]);

py::array_t<float>
medialAxis(const py::object& xyz, const py::kwargs& kwargs)
{
  const MedialAxisParameters parameters = parametersFrom(kwargs, axis_fields, "medial_axis");
  const pcl::PointCloud<pcl::PointXYZ>::Ptr cloud = cloudFrom(xyz);
  pcl_decoration::MedialAxisEstimation<pcl::PointXYZ> estimation;
  pcl::PointCloud<pcl_decoration::AxisPoint> axis;
  {
    py::gil_scoped_release released;
    const QuietPclConsole quiet;
    estimation.setInputCloud(cloud);
    estimation.setParameters(parameters);
    estimation.compute(axis);
  }
  if (axis.empty())
    throw py::value_error(estimation.getErrorMessage().empty() ? std::string("No medial axis.")
                                                               : estimation.getErrorMessage());
  py::array_t<float> result({static_cast<py::ssize_t>(axis.size()), axis_column_count});
  auto out = result.mutable_unchecked<2>();
  for (std::size_t i = 0; i < axis.size(); ++i)
  {
    const pcl_decoration::AxisPoint& a = axis[i];
    const float values[axis_column_count] = {a.x,           a.y,           a.z,         a.tangent[0], a.tangent[1],
                                             a.tangent[2],  a.normal[0],   a.normal[1], a.normal[2],  a.binormal[0],
                                             a.binormal[1], a.binormal[2], a.radius,    a.arc_length};
    for (py::ssize_t c = 0; c < axis_column_count; ++c)
      out(static_cast<py::ssize_t>(i), c) = values[c];
  }
  return result;
}
}  // namespace

PYBIND11_MODULE(pcl_decoration, m)
{
  m.doc() = "Segmentation of the decoration (bands, cords, beads) of a scanned limb from its body "
            "(DecorationSegmentationPipeline of the C++ library pcl_decoration).";
  py::options options;
  options.disable_function_signatures();  // each docstring starts with its own, keywords included

  m.def("segment", &segment, py::arg("xyz"),
        ("segment(xyz, *, return_heights=False, return_filled=False, **parameters)\n\n"
         "Labels of the points xyz (a float32 or float64 numpy array of shape (N, 3); float64 is "
         "rounded to float32): a uint32 array of shape (N,), 0 for the background and k for the "
         "points of the k-th decoration part, largest first; the segment tool's labels on the same "
         "points, bit for bit. Non-finite points get 0.\n"
         "return_heights=True: (labels, heights), heights a float32 array of shape (N,), each "
         "point's height above the base surface (method 'refined'; NaN where a point has none, "
         "and everywhere with method 'template').\n"
         "return_filled=True: the points generated on the base surface where the decoration was "
         "removed and where the scan has holes, a float32 array of shape (M, 3), last in the tuple "
         "(method 'refined'; the completed background is xyz[labels == 0] and these, as the "
         "segment tool's --filled writes it).\n"
         "A bad parameter or a cloud the pipeline cannot segment raises ValueError with the "
         "library's message; an unknown keyword TypeError. Keywords, with their defaults (the "
         "fields of DecorationSegmentationParameters; axis_*, segmentation_*, base_surface_*, "
         "refinement_* those of its stages):" +
         keywordList(pipeline_fields))
            .c_str());
  m.def("medial_axis", &medialAxis, py::arg("xyz"),
        ("medial_axis(xyz, **parameters)\n\n"
         "The medial axis of the limb xyz (as for segment()), the principal branch in order: a "
         "float32 array of shape (M, 14), the columns AXIS_COLUMNS (x y z, the frame's tangent, "
         "normal and binormal, the local radius and the arc length). Failure: ValueError with the "
         "library's message. Keywords, with their defaults (the fields of MedialAxisParameters):" +
         keywordList(axis_fields))
            .c_str());
  m.def(
      "pcl_console_level", [] { return static_cast<int>(pcl::console::getVerbosityLevel()); },
      "pcl_console_level()\n\nPCL's console verbosity in this process (pcl::console::VERBOSITY_LEVEL: "
      "0 always ... 5 verbose). segment() and medial_axis() set it to 0 while they run (their "
      "errors are exceptions) and put it back when they return.");
  m.def(
      "default_parameters", [] { return defaultsOf(pipeline_fields); },
      "default_parameters()\n\nThe keywords of segment() and their defaults (a default-constructed "
      "DecorationSegmentationParameters).");
  m.def(
      "default_axis_parameters", [] { return defaultsOf(axis_fields); },
      "default_axis_parameters()\n\nThe keywords of medial_axis() and their defaults (a default-constructed "
      "MedialAxisParameters).");
  py::tuple columns(axis_column_count);
  for (py::ssize_t c = 0; c < axis_column_count; ++c)
    columns[static_cast<std::size_t>(c)] = py::str(axis_columns[c]);
  m.attr("AXIS_COLUMNS") = columns;
}
