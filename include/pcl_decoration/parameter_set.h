#pragma once
/**
 * \file parameter_set.h
 * \brief ParameterSet: the one parameter struct of a stage, set and read whole; and the one-line
 *        error that names a parameter out of its range.
 */

#include <sstream>
#include <string>

namespace pcl_decoration
{
namespace detail
{
/** \brief The error line of parameter \a name (the struct's field) whose \a value is out of its
 *  \a range: "invalid parameter NAME = VALUE (must be RANGE)". Each stage's check of its struct
 *  returns the first one, field by field in the struct's order, or an empty string. */
inline std::string
parameterOutOfRange(const char* name, double value, const char* range)
{
  std::ostringstream line;
  line << "invalid parameter " << name << " = " << value << " (must be " << range << ")";
  return line.str();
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
