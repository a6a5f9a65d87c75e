#pragma once
/**
 * \file stage.h
 * \brief What the stages share: the report of a failed call (Stage), and the base surface and
 *        limb chart input and checks of the stages that work on a surface (SurfaceStage).
 */

#include <pcl_decoration/bspline_surface.h>
#include <pcl_decoration/limb_chart.h>

#include <pcl/console/print.h>
#include <pcl/pcl_base.h>
#include <pcl/types.h>

#include <cmath>

#include <string>

namespace pcl_decoration
{
/** \brief The error report of a stage: one line naming the problem of its last failed call
 *  (getErrorMessage; empty after a call that succeeded), also printed through PCL's console as
 *  "[pcl_decoration::<class>::<call>] <line>".
 *
 * \a Base is the PCL class the stage is (pcl::PCLBase, pcl::Feature, pcl::FilterIndices), so the
 * stage composes with PCL's own; \a Derived is the stage itself, which names the class
 * (getClassName ()) in the printed line.
 *
 * \code
 * template <typename PointT>
 * class MyStage : public pcl_decoration::Stage<MyStage<PointT>, pcl::PCLBase<PointT>>
 * {
 * public:
 *   static std::string getClassName () { return "MyStage"; }
 *   void compute () { error_.clear (); if (!input_) { reportError ("compute", "no input cloud"); return; } ... }
 * };
 * \endcode
 */
template <typename Derived, typename Base>
class Stage : public Base
{
public:
  using Base::Base;

  /** \brief One line naming the problem of the last failed call (empty after success). */
  const std::string&
  getErrorMessage() const
  {
    return error_;
  }

protected:
  /** \brief Keeps \a message as the error of the call named \a call and prints it with PCL_ERROR;
   *  returns false (so that a failing check can `return reportError (...)`). */
  bool
  reportError(const char* call, const std::string& message)
  {
    error_ = message;
    PCL_ERROR("[pcl_decoration::%s::%s] %s\n", static_cast<const Derived&>(*this).getClassName().c_str(), call,
              message.c_str());
    return false;
  }

  /** \brief Begins the call named \a call: clears the last error and checks the input, a cloud
   *  with points and usable indices (PCL's initCompute). False, with the error reported, when a
   *  check fails. */
  bool
  startCall(const char* call)
  {
    error_.clear();
    if (!this->input_ || this->input_->empty())
      return reportError(call, "no input cloud (or an empty one)");
    if (!this->initCompute())
      return reportError(call, "no usable input indices");
    return true;
  }

  /** \brief The entries of the indices whose points are finite (x, y and z), in their order. */
  pcl::Indices
  finiteIndices() const
  {
    pcl::Indices finite;
    finite.reserve(this->indices_->size());
    for (const auto index : *this->indices_)
    {
      const auto& point = (*this->input_)[index];
      if (std::isfinite(point.x) && std::isfinite(point.y) && std::isfinite(point.z))
        finite.push_back(index);
    }
    return finite;
  }

  std::string error_;
};

/** \brief Declares, in a stage's protected section, the names its template body takes from its
 *  bases (a class template does not see a dependent base's names unqualified): StageBase (the
 *  Stage given as the argument), its call start, error report and finite indices, and PCL's
 *  input and its checks. */
#define PCL_DECORATION_STAGE_USING(...)                                                                                \
  using StageBase = __VA_ARGS__;                                                                                       \
  using StageBase::error_;                                                                                             \
  using StageBase::reportError;                                                                                        \
  using StageBase::finiteIndices;                                                                                      \
  using StageBase::startCall;                                                                                          \
  using StageBase::input_;                                                                                             \
  using StageBase::indices_;                                                                                           \
  using StageBase::initCompute;                                                                                        \
  using StageBase::deinitCompute

/** \brief A stage that works on a limb's base surface (BSplineSurface, from BSplineSurfaceFitting):
 *  the height refinement, the hole filling and the solids. Adds the surface to the input and to
 *  the checks every call of theirs begins with, and the optional limb chart (ChartInput) whose
 *  coordinates spare projecting the points around the surface's axis. */
template <typename Derived, typename PointT>
class SurfaceStage : public Stage<Derived, pcl::PCLBase<PointT>>, public ChartInput
{
public:
  /** \brief The base surface (required), with its axis, radius and noise level. */
  void
  setBaseSurface(const BSplineSurface::ConstPtr& surface)
  {
    surface_ = surface;
  }
  BSplineSurface::ConstPtr
  getBaseSurface() const
  {
    return surface_;
  }

protected:
  /** \brief Stage::startCall, and a base surface. False, with the error reported, when a check fails. */
  bool
  initSurfaceCompute(const char* call)
  {
    if (!this->startCall(call))
      return false;
    if (surface_ && !surface_->empty())
      return true;
    this->deinitCompute();
    return this->reportError(call, "no base surface (fit one with BSplineSurfaceFitting)");
  }

  BSplineSurface::ConstPtr surface_;
};

}  // namespace pcl_decoration
