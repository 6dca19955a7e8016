#include "ImageFiles.h"

#include "trav/core/Error.h"
#include "trav/core/InputLimits.h"
#include "trav/io/ImageFile.h"

#include <opencv2/imgcodecs.hpp>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <optional>

namespace trav::io
{
    cv::Mat readImage(const std::string &path, int imread_flags, const std::string &what)
    {
        requireImageWithinLimits(path, what);
        cv::Mat image;
        try
        {
            image = cv::imread(path, imread_flags);
        }
        catch (const cv::Exception &e)
        {
            throw InputError(what + ": cannot be decoded: " + e.what());
        }
        if (image.empty())
            throw InputError(what + ": unreadable, corrupt or not an image format OpenCV can read");
        return image;
    }
}  // namespace trav::io

namespace trav::io::detail
{
    namespace
    {
        namespace fs = std::filesystem;

        /// Reads the next header token of a netpbm file, skipping whitespace and '#' comments.
        std::string nextNetpbmToken(std::istream &in)
        {
            std::string token;
            char c = 0;
            while (in.get(c))
            {
                if (c == '#')
                {
                    std::string comment;
                    std::getline(in, comment);
                    if (!token.empty())
                        break;
                    continue;
                }
                if (std::isspace(static_cast<unsigned char>(c)) != 0)
                {
                    if (!token.empty())
                        break;
                    continue;
                }
                token += c;
            }
            return token;
        }

        /// The maxval of a PGM/PPM file (P2, P3, P5, P6), std::nullopt for other files.
        std::optional<long> netpbmMaxval(const std::string &path)
        {
            std::ifstream in(path, std::ios::binary);
            const std::string magic = nextNetpbmToken(in);
            if (magic != "P2" && magic != "P3" && magic != "P5" && magic != "P6")
                return std::nullopt;
            nextNetpbmToken(in);  // width
            nextNetpbmToken(in);  // height
            const std::string maxval = nextNetpbmToken(in);
            try
            {
                return std::stol(maxval);
            }
            catch (const std::exception &)
            {
                return -1;
            }
        }

        void requireSupportedNetpbm(const std::string &path, const std::string &what)
        {
            const std::optional<long> maxval = netpbmMaxval(path);
            // nav2's GraphicsMagick scales any maxval to its full range; OpenCV does not, so other maxvals
            // would be read differently: refuse them rather than misread them.
            if (maxval && *maxval != 255 && *maxval != 65535)
                throw InputError(what + ": netpbm maxval " + std::to_string(*maxval) +
                                 " is not supported (only 255 and 65535)");
        }

        void requireSupportedLayout(const cv::Mat &image, const std::string &what)
        {
            if (image.depth() != CV_8U && image.depth() != CV_16U)
                throw InputError(what + ": only 8-bit and 16-bit images are supported");
            if (image.channels() < 1 || image.channels() > 4)
                throw InputError(what + ": images with " + std::to_string(image.channels()) +
                                 " channels are not supported");
        }
    }  // namespace

    cv::Mat readImageFile(const std::string &path, const std::string &what)
    {
        requireRegularFile(path, what);
        requireSupportedNetpbm(path, what);
        cv::Mat image = readImage(path, cv::IMREAD_UNCHANGED, what);
        requireSupportedLayout(image, what);
        return image;
    }

    void writeImageFile(const std::string &temp_path, const std::string &target, const cv::Mat &image,
                        const std::vector<int> &params)
    {
        bool written = false;
        try
        {
            written = cv::imwrite(temp_path, image, params);
        }
        catch (const cv::Exception &e)
        {
            throw InputError("cannot write image '" + target + "': " + e.what());
        }
        if (!written)
            throw InputError("cannot write image '" + target + "': OpenCV could not write it");
    }

    void writeTextFile(const std::string &temp_path, const std::string &target, const std::string &text)
    {
        std::ofstream out(temp_path, std::ios::binary | std::ios::trunc);
        out << text;
        out.close();
        if (!out)
            throw InputError("cannot write '" + target + "': writing its temporary file failed");
    }

    std::string folderOf(const std::string &path)
    {
        const fs::path parent = fs::path(path).parent_path();
        return parent.empty() ? std::string(".") : parent.string();
    }

    std::string resolveAgainst(const std::string &folder, const std::string &path)
    {
        if (!path.empty() && path.front() == '/')
            return path;
        return folder + '/' + path;
    }

    std::string withoutExtension(const std::string &path)
    {
        fs::path p(path);
        p.replace_extension();
        return p.string();
    }

    std::string fileNameOf(const std::string &path)
    {
        return fs::path(path).filename().string();
    }
}  // namespace trav::io::detail
