#pragma once
/// \file
/// \brief A pinhole camera with optional plumb_bob (OpenCV / ROS) distortion, and the projection of LiDAR
/// points into its image (the method paper's eq. 1: p_pixel ~ K (R_L2C | T_L2C) p_lidar).

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <optional>
#include <string>

namespace trav::drive
{
    /// \brief The lens distortion models of trav-drive/1.
    enum class DistortionModel
    {
        None,     ///< an ideal pinhole
        PlumbBob  ///< OpenCV's / ROS's 5-coefficient radial-tangential model (k1, k2, p1, p2, k3)
    };

    /// \brief The spelling in drive.yaml: "none" or "plumb_bob".
    const char *toString(DistortionModel model);

    /// \brief plumb_bob coefficients (dimensionless, on normalised image coordinates).
    struct PlumbBobCoefficients
    {
        double k1 = 0.0;  ///< radial, r^2
        double k2 = 0.0;  ///< radial, r^4
        double p1 = 0.0;  ///< tangential
        double p2 = 0.0;  ///< tangential
        double k3 = 0.0;  ///< radial, r^6
    };

    /// \brief Where a point lands in an image.
    struct CameraPixel
    {
        /// \brief Pixel coordinates [px] (u = column, v = row) in OpenCV's convention: the centre of the
        /// top-left pixel is (0, 0), so pixel (col, row) = (round(u), round(v)).
        Eigen::Vector2d uv;
        double depth = 0.0;  ///< z of the point in the camera frame [m] (> 0)
    };

    /// \brief One camera of a drive: image size, intrinsics, distortion, extrinsics.
    struct CameraModel
    {
        std::string name;    ///< unique within a drive; frames.csv's column is `camera_<name>`
        std::string folder;  ///< its images' folder, relative to the drive
        int width = 0;       ///< image width [px], > 0
        int height = 0;      ///< image height [px], > 0
        /// \brief Intrinsics [px]: [fx s cx; 0 fy cy; 0 0 1] (fx, fy > 0; OpenCV ignores the skew s,
        /// this model applies it).
        Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
        DistortionModel distortion_model = DistortionModel::None;
        PlumbBobCoefficients distortion;  ///< used only with DistortionModel::PlumbBob
        /// \brief LiDAR frame -> camera frame (the paper's R_L2C | T_L2C; translation [m]). The camera
        /// frame is OpenCV's: z along the optical axis, x right, y down.
        Eigen::Isometry3d T_camera_lidar = Eigen::Isometry3d::Identity();

        /// \brief Projects a point given in the LiDAR frame [m] into the image (eq. 1).
        ///
        /// p_cam = T_camera_lidar p; (x, y) = (p_cam.x / p_cam.z, p_cam.y / p_cam.z); with plumb_bob,
        /// r^2 = x^2 + y^2, radial = 1 + k1 r^2 + k2 r^4 + k3 r^6,
        /// x' = x radial + 2 p1 x y + p2 (r^2 + 2 x^2), y' = y radial + p1 (r^2 + 2 y^2) + 2 p2 x y
        /// (exactly cv::projectPoints); then (u, v, 1) = K (x', y', 1).
        ///
        /// \return std::nullopt when the point is not in front of the camera (p_cam.z <= 1e-6 m), when it
        /// lies beyond the radius where the radial distortion stops growing with r (there the model
        /// folds far-off points back into the image; OpenCV does not guard against that), or when
        /// (u, v) is outside the image: the image covers -0.5 <= u < width - 0.5, -0.5 <= v < height - 0.5.
        std::optional<CameraPixel> projectWithDepth(const Eigen::Vector3d &p_lidar) const;

        /// \brief projectWithDepth() without the depth: the pixel coordinates [px], or std::nullopt.
        std::optional<Eigen::Vector2d> project(const Eigen::Vector3d &p_lidar) const;

        /// \brief Empty when valid, else what is wrong (names the field).
        std::string validate() const;
    };
}  // namespace trav::drive
