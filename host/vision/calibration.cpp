// Calibration files through cv::FileStorage, and chessboard calibration through cv::calibrateCamera.
#include "calibration.hpp"

#include <cmath>
#include <numbers>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "io/image_file.hpp"

namespace wmaze::vision {

CameraCalibration ideal_calibration(cv::Size image_size, double fov_deg) {
  CameraCalibration c;
  c.image_size = image_size;
  const double f = 0.5 * image_size.width / std::tan(0.5 * fov_deg * std::numbers::pi / 180.0);
  c.camera_matrix = cv::Matx33d(f, 0.0, 0.5 * (image_size.width - 1), 0.0, f, 0.5 * (image_size.height - 1), 0.0, 0.0, 1.0);
  return c;
}

CameraCalibration load_calibration(const std::filesystem::path& file) {
  const std::string name = file.string();
  cv::FileStorage fs;
  try {
    if (!fs.open(name, cv::FileStorage::READ)) throw CalibrationError(name + ": cannot open the calibration file");
  } catch (const cv::Exception& e) {
    throw CalibrationError(name + ": not an OpenCV FileStorage file (YAML/JSON/XML), or broken");
  }
  auto need = [&](const char* key) {
    cv::FileNode n = fs[key];
    if (n.empty()) throw CalibrationError(name + ": " + key + ": missing");
    return n;
  };
  CameraCalibration c;
  try {
    cv::FileNode w = need("image_width");
    cv::FileNode h = need("image_height");
    if (!w.isInt() || !h.isInt() || static_cast<int>(w) <= 0 || static_cast<int>(h) <= 0) {
      throw CalibrationError(name + ": image_width/image_height: must be positive integers");
    }
    c.image_size = cv::Size(static_cast<int>(w), static_cast<int>(h));
    if (const std::string p = io::image_size_problem(c.image_size.width, c.image_size.height); !p.empty()) {
      throw CalibrationError(name + ": image_width/image_height: " + p);
    }
    cv::Mat k;
    need("camera_matrix") >> k;
    if (k.rows != 3 || k.cols != 3) throw CalibrationError(name + ": camera_matrix: must be a 3 x 3 matrix");
    k.convertTo(k, CV_64F);
    c.camera_matrix = cv::Matx33d(k.ptr<double>());
    if (!(c.camera_matrix(0, 0) > 0.0 && c.camera_matrix(1, 1) > 0.0)) {
      throw CalibrationError(name + ": camera_matrix: the focal lengths must be positive");
    }
    cv::Mat d;
    need("distortion_coefficients") >> d;
    if (d.total() != 5 && d.total() != 4) {
      throw CalibrationError(name + ": distortion_coefficients: need k1 k2 p1 p2 [k3] (4 or 5 values)");
    }
    d = d.reshape(1, 1);
    d.convertTo(d, CV_64F);
    for (int i = 0; i < static_cast<int>(d.total()); ++i) c.distortion[i] = d.at<double>(0, i);
    if (cv::FileNode rms = fs["rms_px"]; !rms.empty()) c.rms_px = static_cast<double>(rms);
  } catch (const cv::Exception& e) {
    throw CalibrationError(name + ": malformed calibration (a key of the wrong type or shape)");
  }
  return c;
}

void save_calibration(const std::filesystem::path& file, const CameraCalibration& c) {
  cv::FileStorage fs(file.string(), cv::FileStorage::WRITE);
  if (!fs.isOpened()) throw CalibrationError(file.string() + ": cannot write the calibration file");
  fs << "image_width" << c.image_size.width;
  fs << "image_height" << c.image_size.height;
  fs << "camera_matrix" << cv::Mat(c.camera_matrix);
  fs << "distortion_coefficients" << cv::Mat(c.distortion).reshape(1, 1);
  fs << "rms_px" << c.rms_px;
}

CalibrationRun calibrate_from_chessboards(const std::vector<cv::Mat>& images, const ChessboardSpec& board) {
  CalibrationRun run;
  const cv::Size pattern(board.inner_cols, board.inner_rows);
  std::vector<cv::Point3f> object;
  for (int j = 0; j < board.inner_rows; ++j) {
    for (int i = 0; i < board.inner_cols; ++i) {
      object.emplace_back(static_cast<float>(i * board.square_m), static_cast<float>(j * board.square_m), 0.0f);
    }
  }
  std::vector<std::vector<cv::Point3f>> objects;
  std::vector<std::vector<cv::Point2f>> corners_all;
  cv::Size size;
  for (std::size_t i = 0; i < images.size(); ++i) {
    const cv::Mat& img = images[i];
    if (size.empty()) size = img.size();
    if (img.size() != size) throw CalibrationError("image " + std::to_string(i) + ": a different size from the first image");
    cv::Mat grey;
    if (img.channels() == 3) {
      cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY);
    } else {
      grey = img;
    }
    std::vector<cv::Point2f> corners;
    if (!cv::findChessboardCorners(grey, pattern, corners, cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE)) {
      run.rejected.push_back(static_cast<int>(i));
      continue;
    }
    cv::cornerSubPix(grey, corners, cv::Size(5, 5), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS | cv::TermCriteria::COUNT, 50, 1e-3));
    objects.push_back(object);
    corners_all.push_back(corners);
    run.used.push_back(static_cast<int>(i));
  }
  if (objects.size() < 3) {
    throw CalibrationError("the chessboard (" + std::to_string(board.inner_cols) + " x " + std::to_string(board.inner_rows) +
                           " inner corners) was found in " + std::to_string(objects.size()) + " image(s); need at least 3");
  }
  cv::Mat k, d;
  std::vector<cv::Mat> rvecs, tvecs;
  const double rms = cv::calibrateCamera(objects, corners_all, size, k, d, rvecs, tvecs, 0,
                                         cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-12));
  run.calibration.image_size = size;
  run.calibration.camera_matrix = cv::Matx33d(k.ptr<double>());
  d = d.reshape(1, 1);
  for (int i = 0; i < 5 && i < static_cast<int>(d.total()); ++i) run.calibration.distortion[i] = d.at<double>(0, i);
  run.calibration.rms_px = rms;
  return run;
}

}  // namespace wmaze::vision
