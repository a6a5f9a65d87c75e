#pragma once
/**
 * \file parameter_set.h
 * \brief ParameterSet: the one parameter struct of a stage, set and read whole; and the ranges
 *        its fields must lie in, with the one-line error that names a field out of its range.
 */

#include <cmath>
#include <initializer_list>
#include <limits>
#include <sstream>
#include <string>

namespace pcl_decoration
{
/** \brief The values a parameter may take: between a lower and an upper bound, each closed or
 *  open (an infinite one: none), and finite or not. NaN lies in no range. */
struct ParameterRange
{
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  bool lower_open = false;
  bool upper_open = false;
  bool finite = false;

  bool
  contains(double value) const
  {
    if (std::isnan(value) || (finite && !std::isfinite(value)))
      return false;
    return (lower_open ? value > lower : value >= lower) && (upper_open ? value < upper : value <= upper);
  }

  /** \brief As a message says it: ">= 0", "> 0 and finite", "in [0, 1)", "finite". */
  std::string
  text() const
  {
    std::ostringstream line;
    const bool low = std::isfinite(lower), high = std::isfinite(upper);
    if (low && high)
      line << "in " << (lower_open ? "(" : "[") << lower << ", " << upper << (upper_open ? ")" : "]");
    else if (low)
      line << (lower_open ? "> " : ">= ") << lower;
    else if (high)
      line << (upper_open ? "< " : "<= ") << upper;
    if (finite && !(low && high))
      line << (low || high ? " and finite" : "finite");
    return line.str();
  }
};

/** \brief [a, inf). */
inline ParameterRange
atLeast(double a)
{
  return ParameterRange{a};
}
/** \brief (a, inf). */
inline ParameterRange
above(double a)
{
  return ParameterRange{a, std::numeric_limits<double>::infinity(), true};
}
/** \brief From \a a to \a b, each end closed unless said open. */
inline ParameterRange
between(double a, double b, bool a_open = false, bool b_open = false)
{
  return ParameterRange{a, b, a_open, b_open};
}
/** \brief \a range, finite values only. */
inline ParameterRange
finiteIn(ParameterRange range)
{
  range.finite = true;
  return range;
}

namespace detail
{
/** \brief One field of a parameter struct as its check lists it: the field's name, its value and
 *  the range it must lie in. */
struct ParameterEntry
{
  template <typename Value>
  ParameterEntry(const char* field, Value field_value, const ParameterRange& field_range)
    : name(field), value(static_cast<double>(field_value)), range(field_range)
  {}
  const char* name;
  double value;
  ParameterRange range;
};

/** \brief The error line of parameter \a name (the struct's field) whose \a value is out of its
 *  \a range: "invalid parameter NAME = VALUE (must be RANGE)". */
inline std::string
parameterOutOfRange(const char* name, double value, const std::string& range)
{
  std::ostringstream line;
  line << "invalid parameter " << name << " = " << value << " (must be " << range << ")";
  return line.str();
}

/** \brief The first of \a entries out of its range, as parameterOutOfRange says it, or an empty
 *  string: the check of a stage whose parameters are members rather than a struct (a parameter
 *  struct's check walks its ParameterTable, parameter_table.h). */
inline std::string
firstOutOfRange(std::initializer_list<ParameterEntry> entries)
{
  for (const ParameterEntry& entry : entries)
    if (!entry.range.contains(entry.value))
      return parameterOutOfRange(entry.name, entry.value, entry.range.text());
  return std::string();
}
}  // namespace detail

/** \brief The parameters of a stage, one struct (HeightRefinementParameters, MedialAxisParameters,
 *  ...) whose fields each carry their default and their documentation: the stage reads
 *  parameters_, a caller sets and reads the struct whole. Every stage derives from it beside its
 *  PCL base (docs/design.md §1), so that the accessors are written once.
 *
 * \code
 * pcl_decoration::HeightRefinementParameters parameters = refinement.getParameters ();
 * parameters.blob_threshold = 2.5;
 * refinement.setParameters (parameters);
 * \endcode
 */
template <typename Parameters>
class ParameterSet
{
public:
  /** \brief All parameters at once (see the struct's fields for each one's meaning and default). */
  void
  setParameters(const Parameters& parameters)
  {
    parameters_ = parameters;
  }
  const Parameters&
  getParameters() const
  {
    return parameters_;
  }

protected:
  Parameters parameters_;
};
}  // namespace pcl_decoration
