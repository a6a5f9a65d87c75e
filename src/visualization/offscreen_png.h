#pragma once
/**
 * \file offscreen_png.h
 * \brief Private helpers of the picture writers: checking an output path, and saving an
 *        offscreen render window to PNG (vtkWindowToImageFilter + vtkPNGWriter).
 */

#include <pcl/console/print.h>

#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkRenderWindow.h>
#include <vtkWindowToImageFilter.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace pcl_decoration
{
namespace visualization
{
namespace detail
{
/** \brief Largest image side accepted: offscreen framebuffers beyond it fail in the GL driver. */
constexpr int kMaxImageSide = 16384;

/** \brief True when \a path names a file (not a folder) in an existing, writable folder. */
inline bool
writableLocation(const std::string& path)
{
  std::error_code ec;
  const std::filesystem::path file(path);
  const std::filesystem::path folder = file.parent_path().empty() ? std::filesystem::path(".") : file.parent_path();
  return !file.filename().empty() && std::filesystem::is_directory(folder, ec) && ::access(folder.c_str(), W_OK) == 0 &&
         !std::filesystem::is_directory(file, ec);
}

/** \brief VTK's X render window aborts the program when it finds no X server: refuse early,
 *  with a hint, when DISPLAY is not even set. */
inline bool
displayAvailable(const char* caller)
{
  const char* display = std::getenv("DISPLAY");
  if (display && *display)
    return true;
  PCL_ERROR("[%s] no X display (DISPLAY is unset): run under xvfb-run -a or scripts/with_display.sh.\n", caller);
  return false;
}

/** \brief Renders \a window and writes its pixels (RGB, back buffer) to \a png_path; on failure
 *  removes any partial file, reports with PCL_ERROR under \a caller and returns false. */
inline bool
writeWindowPng(vtkRenderWindow& window, const std::string& png_path, const char* caller)
{
  window.Render();
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(&window);
  grab->SetInputBufferTypeToRGB();
  grab->ReadFrontBufferOff();
  grab->Update();
  vtkNew<vtkPNGWriter> writer;
  writer->SetFileName(png_path.c_str());
  writer->SetInputConnection(grab->GetOutputPort());
  writer->Write();
  if (writer->GetErrorCode() == 0)
    return true;
  std::error_code ec;
  std::filesystem::remove(png_path, ec);
  PCL_ERROR("[%s] writing %s failed.\n", caller, png_path.c_str());
  return false;
}
}  // namespace detail
}  // namespace visualization
}  // namespace pcl_decoration
