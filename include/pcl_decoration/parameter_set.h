#pragma once
/**
 * \file parameter_set.h
 * \brief ParameterSet: the one parameter struct of a stage, set and read whole.
 */

namespace pcl_decoration
{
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
