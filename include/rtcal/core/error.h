#pragma once

/// \file
/// The one error convention of rtcal.
///
/// rtcal is linked into other programs (range-instrumentation software, the `rtcal_ba` front end),
/// so the library never aborts, exits or prints. Every failure that caller input, a file or a
/// device can cause is thrown as an `rtcal::Error` or one of its subclasses below. A message always
/// says what was found, what was expected and where (file, line, field, parameter), for example
///
///     principal distance must be > 0 mm, got -165 (calib/cameras/wild-p30.yaml: line 4, field
///     c_mm)
///
/// Outcomes that are expected rather than wrong (a point behind the camera, a solve that stopped at
/// its iteration limit) are values, not exceptions: see the `Summary` types of each module.
///
/// Catch `rtcal::Error` to handle everything; switch on `kind()` (or catch a subclass) to tell bad
/// input from a failed solve or a device fault.
///
///     try {
///       auto fit = rtcal::surface::FitParaboloid(points, options);
///     } catch (const rtcal::InputError& e) {
///       // e.location().file, e.location().line, e.what()
///     } catch (const rtcal::Error& e) {
///       // e.kind(), e.what()
///     }

#include <stdexcept>
#include <string>

#include "rtcal/export.h"

namespace rtcal {

/// What went wrong, coarsely; one value per subclass of `Error`.
enum class ErrorKind {
  kInvalidArgument,  ///< A function argument outside its documented domain.
  kInput,            ///< A file or record that is malformed, incomplete or inconsistent.
  kGeometry,         ///< Degenerate geometry: too few points, coplanar/collinear sets, rank defect.
  kSolve,            ///< A numerical solve that failed (diverged, non-finite values, solver error).
  kDevice,           ///< A USB device or the operating system refused or failed an operation.
  kOutput,           ///< An output that could not be written (full disk, permissions).
  kInternal,         ///< A broken invariant inside rtcal: a bug, please report it.
};

/// A stable lower-case name for `kind` ("invalid-argument", "input", …), for logs and JSON.
RTCAL_EXPORT const char* ErrorKindName(ErrorKind kind) noexcept;

/// Where in an input a problem was found. Every member is optional; empty members are left out of
/// `ToString()`. Lines and columns count from 1; 0 means "not known".
struct RTCAL_EXPORT InputLocation {
  std::string file;   ///< Path as the user gave it.
  int line = 0;       ///< 1-based line number, 0 when unknown.
  int column = 0;     ///< 1-based column number, 0 when unknown.
  std::string field;  ///< Field, key or column name ("cameras[0].c_mm", "z_mm").

  /// "file: line L, column C, field F" with the unknown parts left out; empty when nothing is
  /// known.
  std::string ToString() const;
};

/// Base of every exception rtcal throws. `what()` is the complete, human-readable message, safe to
/// print: a control character other than newline and tab, or a byte that is not UTF-8, that an
/// input put into it reads `\xNN`.
class RTCAL_EXPORT Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, const std::string& message);
  ~Error() override;

  ErrorKind kind() const noexcept { return kind_; }

 private:
  ErrorKind kind_;
};

/// A function argument outside its documented domain (negative sigma, empty point set passed where
/// the header requires at least one, mismatched sizes).
class RTCAL_EXPORT InvalidArgumentError : public Error {
 public:
  /// `parameter` names the argument, `expected` the domain, `found` the offending value:
  /// "sigma_mm must be > 0, got -0.02".
  InvalidArgumentError(const std::string& parameter, const std::string& expected,
                       const std::string& found);
  /// A message that does not fit the parameter/expected/found pattern.
  explicit InvalidArgumentError(const std::string& message);
  ~InvalidArgumentError() override;
};

/// A malformed, incomplete or inconsistent input file or record. Carries the location separately so
/// that a caller can point an editor at it; `what()` already contains it.
class RTCAL_EXPORT InputError : public Error {
 public:
  /// `problem` says what was found and what was expected; `where` says where.
  InputError(const std::string& problem, InputLocation where);
  ~InputError() override;

  const InputLocation& location() const noexcept { return location_; }
  /// The message without the location suffix.
  const std::string& problem() const noexcept { return problem_; }

 private:
  std::string problem_;
  InputLocation location_;
};

/// Degenerate geometry: too few points, coplanar or collinear sets, near-parallel rays, or normal
/// equations with a rank defect. The message names the parameters left undetermined.
class RTCAL_EXPORT GeometryError : public Error {
 public:
  explicit GeometryError(const std::string& message);
  ~GeometryError() override;
};

/// A numerical solve that failed in a way no result can be reported for (the solver itself failed,
/// non-finite values appeared). A solve that merely did not converge is reported in its Summary.
class RTCAL_EXPORT SolveError : public Error {
 public:
  explicit SolveError(const std::string& message);
  ~SolveError() override;
};

/// A USB device or the operating system failed an operation. `code` is the library's own error code
/// (libusb's negative `LIBUSB_ERROR_*`, or `errno`), `code_name` its symbolic name and `code_text`
/// its description, so that the message reads
///
///     libusb_open(16c0:05df "USBRelay2"): LIBUSB_ERROR_ACCESS (-3): Access denied (insufficient
///     permissions)
class RTCAL_EXPORT DeviceError : public Error {
 public:
  DeviceError(const std::string& operation, int code, const std::string& code_name,
              const std::string& code_text);
  /// A device fault that has no library error code (a read-back mismatch, an unplugged board).
  explicit DeviceError(const std::string& message);
  ~DeviceError() override;

  /// The library's error code; 0 when the fault had none.
  int code() const noexcept { return code_; }
  const std::string& code_name() const noexcept { return code_name_; }

 private:
  int code_ = 0;
  std::string code_name_;
};

/// An output file or directory that could not be written: a full disk, a read-only file system,
/// missing permissions. Not the input's fault, so not an `InputError`; `path()` is what could
/// not be written, and `what()` reads "cannot write output (rename: No space left on device):
/// out/results.json".
class RTCAL_EXPORT OutputError : public Error {
 public:
  /// `problem` says what failed and why ("cannot write output (write: …)"); `path` where.
  OutputError(const std::string& problem, std::string path);
  ~OutputError() override;

  const std::string& path() const noexcept { return path_; }

 private:
  std::string path_;
};

/// A broken invariant inside rtcal. Never caused by input alone; seeing one is a bug.
class RTCAL_EXPORT InternalError : public Error {
 public:
  explicit InternalError(const std::string& message);
  ~InternalError() override;
};

}  // namespace rtcal
