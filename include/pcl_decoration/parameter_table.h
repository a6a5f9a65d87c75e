#pragma once
/**
 * \file parameter_table.h
 * \brief ParameterTable: the one description of a parameter struct's fields (name, range, the
 *        tools' option and help line) that the stage's check, the tools' options and --help, and
 *        the robustness tests all read, so that a parameter is written down once.
 *
 * A parameter struct X declares `ParameterTable<X> parameterFields(const X*)` in its header and
 * defines it beside its stage, one numberField / switchField / choiceField per field in the
 * struct's order; parameterTable<X>() builds the table from it once.
 */

#include <pcl_decoration/parameter_set.h>

#include <cmath>
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace pcl_decoration
{
/** \brief One field of the parameter struct \a P.
 *
 * \code
 * for (const auto& field : pcl_decoration::parameterTable<pcl_decoration::BSplineSurfaceParameters>())
 *   std::cout << field.name << ": " << field.help << "\n";
 * \endcode
 */
template <typename P>
struct ParameterField
{
  /** \brief What the field holds: a real number, a whole number, a switch (bool) or one of named
   *  choices (an enumeration). */
  enum class Kind
  {
    Real,    ///< a real number (float, double)
    Count,   ///< a whole number (an integer type)
    Switch,  ///< a bool, set by an option without a value
    Choice   ///< an enumeration, one word per value
  };
  std::string name;     ///< the struct's field, as a refusal names it ("knot_spacing")
  std::string option;   ///< the tools' option, without "--" and a tool's prefix; empty: none
  std::string value;    ///< the value's placeholder in the help ("D"); empty for a switch
  std::string help;     ///< the help line; lines after the first ('\n') are indented under it
  std::string derived;  ///< what a default of 0 becomes ("0.75 R"); empty: the default is shown
  Kind kind = Kind::Real;
  ParameterRange range;                              ///< the values a Real or a Count may take
  bool switch_to = true;                             ///< the value a Switch option sets (its default is the other one)
  std::vector<std::pair<std::string, int>> choices;  ///< a Choice's names and values
  std::function<double(const P&)> get;               ///< the value (a Switch 0 / 1, a Choice its int)
  std::function<void(P&, double)> set;               ///< sets it (a Count truncates and saturates)
  std::function<std::string(const P&)> shown;        ///< the value as the help shows it
};

/** \brief The fields of the parameter struct \a P, in the struct's order. */
template <typename P>
using ParameterTable = std::vector<ParameterField<P>>;

namespace detail
{
/** \brief \a v as the field type \a T: an integer saturates at its type's bounds (NaN: 0), so that
 *  setting a count from any number is defined. */
template <typename T>
T
fieldValue(double v)
{
  if constexpr (std::is_integral<T>::value)
  {
    if (std::isnan(v))
      return T(0);
    const double low = static_cast<double>(std::numeric_limits<T>::lowest());
    const double high = static_cast<double>(std::numeric_limits<T>::max());
    return v <= low ? std::numeric_limits<T>::lowest() : v >= high ? std::numeric_limits<T>::max() : static_cast<T>(v);
  }
  else
    return static_cast<T>(v);
}

template <typename T>
std::string
shownValue(const T& value)
{
  std::ostringstream text;
  text << value;
  return text.str();
}

}  // namespace detail

/** \brief A field of type \a T (a real type: Kind::Real; an integer type: Kind::Count). */
template <typename P, typename T>
ParameterField<P>
numberField(std::string name, std::string option, std::string value, T P::*member, ParameterRange range,
            std::string help, std::string derived = "")
{
  ParameterField<P> field;
  field.name = std::move(name);
  field.option = std::move(option);
  field.value = std::move(value);
  field.help = std::move(help);
  field.derived = std::move(derived);
  field.kind = std::is_integral<T>::value ? ParameterField<P>::Kind::Count : ParameterField<P>::Kind::Real;
  field.range = range;
  field.get = [member](const P& p) { return static_cast<double>(p.*member); };
  field.set = [member](P& p, double v) { p.*member = detail::fieldValue<T>(v); };
  field.shown = [member](const P& p) { return detail::shownValue(p.*member); };
  return field;
}

/** \brief A bool field whose option sets it to \a to. */
template <typename P>
ParameterField<P>
switchField(std::string name, std::string option, bool P::*member, bool to, std::string help)
{
  ParameterField<P> field;
  field.name = std::move(name);
  field.option = std::move(option);
  field.help = std::move(help);
  field.kind = ParameterField<P>::Kind::Switch;
  field.switch_to = to;
  field.get = [member](const P& p) { return p.*member ? 1. : 0.; };
  field.set = [member](P& p, double v) { p.*member = v != 0.; };
  return field;
}

/** \brief An enumeration field, one name per value. */
template <typename P, typename E>
ParameterField<P>
choiceField(std::string name, std::string option, std::string value, E P::*member,
            const std::vector<std::pair<std::string, E>>& names, std::string help)
{
  ParameterField<P> field;
  field.name = std::move(name);
  field.option = std::move(option);
  field.value = std::move(value);
  field.help = std::move(help);
  field.kind = ParameterField<P>::Kind::Choice;
  for (const auto& [word, choice] : names)
    field.choices.emplace_back(word, static_cast<int>(choice));
  field.get = [member](const P& p) { return static_cast<double>(static_cast<int>(p.*member)); };
  field.set = [member](P& p, double v) { p.*member = static_cast<E>(static_cast<int>(v)); };
  const std::vector<std::pair<std::string, int>> words = field.choices;
  field.shown = [member, words](const P& p) {
    for (const auto& [word, choice] : words)
      if (choice == static_cast<int>(p.*member))
        return word;
    return std::string();
  };
  return field;
}

/** \brief The table of \a P, built once from parameterFields(const P*), the overload each
 *  parameter struct declares in its header and defines next to its stage. */
template <typename P>
const ParameterTable<P>&
parameterTable()
{
  static const ParameterTable<P> table = parameterFields(static_cast<const P*>(nullptr));
  return table;
}

namespace detail
{
/** \brief The first field of \a table whose value in \a p lies outside its range, as
 *  parameterOutOfRange says it, or an empty string. */
template <typename P>
std::string
firstOutOfRange(const ParameterTable<P>& table, const P& p)
{
  for (const ParameterField<P>& field : table)
  {
    if (field.kind != ParameterField<P>::Kind::Real && field.kind != ParameterField<P>::Kind::Count)
      continue;
    const double value = field.get(p);
    if (!field.range.contains(value))
      return parameterOutOfRange(field.name.c_str(), value, field.range.text());
  }
  return std::string();
}

/** \brief The first field of \a p out of its range (its struct's table), or an empty string: the
 *  check every stage with a parameter struct begins with. */
template <typename P>
std::string
firstOutOfRange(const P& p)
{
  return firstOutOfRange(parameterTable<P>(), p);
}
}  // namespace detail
}  // namespace pcl_decoration
