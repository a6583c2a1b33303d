//! The plots' canvas: plotters-canvas's backend, with text measured on the canvas.
//!
//! Contract: [`Canvas`] draws exactly what [`CanvasBackend`] draws (every drawing call is
//! passed through unchanged) and answers `estimate_text_size` with the canvas's own
//! `measureText`, in the font `draw_text` sets: the advance width and the font's ascent
//! plus descent, rounded to pixels. That needs no layout of the page. plotters' own
//! measurement in the browser appends a `<span>` to the page and reads its
//! `offsetHeight`, which forces a layout of the whole page for every label, and the
//! page's other updates have just changed it when a result comes in. The plotting code
//! measures its labels through the backend
//! (`roadid_report::plot`'s legend does too), so every plot on the page is measured here.

use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingBackend, DrawingErrorKind,
};
use plotters_canvas::CanvasBackend;
use wasm_bindgen::JsCast;
use web_sys::{CanvasRenderingContext2d, HtmlCanvasElement};

/// [`CanvasBackend`] on `canvas`, measuring text with the canvas's 2D context.
pub struct Canvas {
    inner: CanvasBackend,
    context: CanvasRenderingContext2d,
}

type Drawn<E> = Result<(), DrawingErrorKind<E>>;
type Error = <CanvasBackend as DrawingBackend>::ErrorType;

impl Canvas {
    /// `None` when the canvas has no 2D context (as [`CanvasBackend`] then).
    pub fn new(canvas: HtmlCanvasElement) -> Option<Self> {
        let context = canvas.get_context("2d").ok()??.dyn_into().ok()?;
        let inner = CanvasBackend::with_canvas_object(canvas)?;
        Some(Self { inner, context })
    }
}

/// The CSS font `CanvasBackend::draw_text` sets for `style`.
fn css_font(style: &impl BackendTextStyle) -> String {
    format!(
        "{} {}px {}",
        style.style().as_str(),
        style.size(),
        style.family().as_str()
    )
}

impl DrawingBackend for Canvas {
    type ErrorType = Error;

    fn get_size(&self) -> (u32, u32) {
        self.inner.get_size()
    }

    fn ensure_prepared(&mut self) -> Drawn<Error> {
        self.inner.ensure_prepared()
    }

    fn present(&mut self) -> Drawn<Error> {
        self.inner.present()
    }

    fn draw_pixel(&mut self, point: BackendCoord, color: BackendColor) -> Drawn<Error> {
        self.inner.draw_pixel(point, color)
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Drawn<Error> {
        self.inner.draw_line(from, to, style)
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Drawn<Error> {
        self.inner.draw_rect(upper_left, bottom_right, style, fill)
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Drawn<Error> {
        self.inner.draw_path(path, style)
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Drawn<Error> {
        self.inner.draw_circle(center, radius, style, fill)
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Drawn<Error> {
        self.inner.fill_polygon(vert, style)
    }

    fn draw_text<S: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &S,
        pos: BackendCoord,
    ) -> Drawn<Error> {
        self.inner.draw_text(text, style, pos)
    }

    fn estimate_text_size<S: BackendTextStyle>(
        &self,
        text: &str,
        style: &S,
    ) -> Result<(u32, u32), DrawingErrorKind<Error>> {
        self.context.set_font(&css_font(style));
        // measureText fails only for a detached context; then nothing is drawn either.
        let Ok(metrics) = self.context.measure_text(text) else {
            return Ok((0, 0));
        };
        let height = metrics.font_bounding_box_ascent() + metrics.font_bounding_box_descent();
        Ok((pixels(metrics.width()), pixels(height)))
    }

    fn blit_bitmap(&mut self, pos: BackendCoord, size: (u32, u32), src: &[u8]) -> Drawn<Error> {
        self.inner.blit_bitmap(pos, size, src)
    }
}

/// A measured length in whole pixels, as `offsetWidth` rounds it.
fn pixels(length: f64) -> u32 {
    if length.is_finite() {
        length.round().clamp(0.0, f64::from(u32::MAX)) as u32
    } else {
        0
    }
}

/// The time under the mouse event `ev` on `canvas`, whose time panels show `view`, if it
/// is over them: the canvas's pixels as drawn, however CSS scales it on the page.
pub fn time_under(
    canvas: &HtmlCanvasElement,
    ev: &web_sys::MouseEvent,
    view: (f64, f64),
) -> Option<f64> {
    let rect = canvas.get_bounding_client_rect();
    let scale = f64::from(canvas.width()) / rect.width().max(1.0);
    let x = (f64::from(ev.client_x()) - rect.left()) * scale;
    roadid_report::plot::time_at_pixel(canvas.width(), view, x)
}
