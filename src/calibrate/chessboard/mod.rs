//! Chessboard intrinsics (placeholder).
